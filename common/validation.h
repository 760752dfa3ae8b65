#pragma once
/// The one validation helper of nanoteleop. Every parameter struct's `ValidateOrThrow()` uses it, so every
/// configuration error reads the same way:
///
///     <struct>.<field> (<value> <unit>) must be <rule>
///     e.g.  cantilever.stiffness (-0.2 N/m) must be > 0
///
/// Values are printed with an SI prefix where the unit is a simple one (`20 nm`, `6.5e-20 J`, `13 kHz`).
/// Validation runs once, at load/construction; per-tick code never calls it.

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "common/error.h"

namespace nanoteleop::common {

/// Formats `value` in `unit` for messages and tables: `FormatQuantity(2e-8, "m")` → "20 nm";
/// compound units are printed with %g ("0.2 N/m"). An empty unit prints the bare number.
std::string FormatQuantity(double value, std::string_view unit);

/// "<struct>.<field> (<value> <unit>) must be <rule>".
std::string FormatValidationMessage(std::string_view struct_name, std::string_view field, double value,
                                    std::string_view unit, std::string_view rule);

[[noreturn]] void ThrowValidationError(std::string_view struct_name, std::string_view field, double value,
                                       std::string_view unit, std::string_view rule);

/// True when every value is finite. Tests the exponent bits with an OR reduction, which vectorises: a scan of
/// the channels of a force curve costs a fraction of reading it (the caller locates the bad value only on failure).
inline bool AllFinite(std::span<const double> values) {
  // exponent + 1 reaches 0x800 (bit 11) only for an all-ones exponent (inf, NaN); shifts, adds and ORs of 64-bit
  // lanes are baseline SSE2, a 64-bit compare is not.
  std::uint64_t non_finite = 0;
  for (const double v : values) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    non_finite |= (((bits >> 52) & 0x7FFU) + 1U) >> 11;
  }
  return non_finite == 0;
}

/// Checks fields of one struct. Each check throws `ValidationError` on the first failure.
/// Non-finite values fail every check with the rule "finite".
class Validator {
 public:
  explicit Validator(std::string_view struct_name) : struct_name_(struct_name) {}

  const Validator& Finite(std::string_view field, double value, std::string_view unit) const;
  const Validator& Positive(std::string_view field, double value, std::string_view unit) const;
  const Validator& NonNegative(std::string_view field, double value, std::string_view unit) const;
  /// lower <= value <= upper.
  const Validator& InClosedRange(std::string_view field, double value, std::string_view unit, double lower,
                                 double upper) const;
  /// lower < value < upper.
  const Validator& InOpenRange(std::string_view field, double value, std::string_view unit, double lower,
                               double upper) const;
  /// lower <= value < upper.
  const Validator& InHalfOpenRange(std::string_view field, double value, std::string_view unit, double lower,
                                   double upper) const;
  /// value > bound, where `bound_text` names the bound for the message ("> formation gap (1.1 nm)").
  const Validator& GreaterThan(std::string_view field, double value, std::string_view unit, double bound,
                               std::string_view bound_text) const;
  /// Custom rule: throws with `rule` unless `ok`.
  const Validator& Require(bool ok, std::string_view field, double value, std::string_view unit,
                           std::string_view rule) const;

  std::string_view struct_name() const { return struct_name_; }

 private:
  std::string struct_name_;
};

}  // namespace nanoteleop::common
