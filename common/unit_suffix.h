#pragma once
/// The unit suffix of a name (docs/conventions.md, "Unit suffixes in names"): CSV columns, JSON keys and summary
/// values end in their SI unit spelled in ASCII, so a reader never guesses the scale.

#include <string>
#include <string_view>

namespace nanoteleop::common {

/// The suffix, with its leading '_', for an SI unit written as common::SiUnitSymbol or a model's field table
/// writes it: a quotient reads `_per_`, a power is its digit, a product joins its factors with `_`, a bare
/// reciprocal drops the 1, and a negative power moves its factor behind `_per_`:
///
///     "Pa" → "_Pa"   "N/m" → "_N_per_m"   "N·s/m", "N*s/m" → "_N_s_per_m"   "m^2", "m²" → "_m2"
///     "J/m^2" → "_J_per_m2"   "m^2/Hz" → "_m2_per_Hz"   "1/V" → "_per_V"   "kg*m^-3" → "_kg_per_m3"
///
/// "" for a dimensionless unit ("" or "1"). Factors are separated by '*', '·' or a space; symbols are kept as
/// written (SI symbols are ASCII).
std::string UnitSuffix(std::string_view unit);

}  // namespace nanoteleop::common
