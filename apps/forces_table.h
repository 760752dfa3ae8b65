#pragma once
/// The `nanoteleop forces` table: the scenario's tip–sample interaction evaluated at a list of gaps, one row per
/// gap with every term and both capillary branches (docs/forces.md).

#include <iosfwd>
#include <string_view>
#include <vector>

#include "contact/tip_sample_contact.h"

namespace nanoteleop::apps {

/// One row of the table, SI (m, N).
struct ForceRow {
  double gap = 0.0;
  double van_der_waals = 0.0;
  double capillary_approach = 0.0;  ///< neck not yet formed until the gap falls below the formation gap
  double capillary_retract = 0.0;   ///< neck formed at contact, ruptures at the rupture distance
  double electrostatic = 0.0;
  double contact = 0.0;
  double total_approach = 0.0;
  double total_retract = 0.0;
};

/// Evaluates every term at `gap` on both branches (static: gap rate 0, so no viscous term).
ForceRow EvaluateForceRow(const contact::TipSampleContact& model, double gap);

/// "0.5 nm,1 nm,2 nm" → SI gaps. Throws common::QuantityError naming `option` and the bad item.
std::vector<double> ParseGapList(std::string_view text, std::string_view option);
/// `points` evenly spaced gaps from `from` to `to` (inclusive). Throws common::ValidationError.
std::vector<double> MakeGapRange(double from, double to, int points);

/// Header `gap_m,van_der_waals_N,capillary_approach_N,capillary_retract_N,electrostatic_N,contact_N,`
/// `total_approach_N,total_retract_N` and one line per row (%.9g).
void WriteForcesCsv(std::ostream& out, const std::vector<ForceRow>& rows);

}  // namespace nanoteleop::apps
