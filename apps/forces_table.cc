#include "apps/forces_table.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

#include "common/quantity.h"
#include "common/validation.h"

namespace nanoteleop::apps {

using common::FormatQuantity;

ForceRow EvaluateForceRow(const contact::TipSampleContact& model, double gap) {
  const nanophysics::CapillaryModel* capillary = model.interaction().capillary();
  const bool neck_on_approach = capillary && capillary->can_form_neck() && gap <= capillary->formation_gap();
  const bool neck_on_retract = capillary && capillary->can_form_neck() && gap < capillary->rupture_distance();
  // The contact column is that of an approaching tip (contact below the formation gap); the JKR/M–D neck beyond
  // it exists only for a tip coming out of contact (a force curve shows it).
  const auto approach = model.CalcForces<double>(neck_on_approach, false, gap, 0.0);
  const auto retract = model.CalcForces<double>(neck_on_retract, false, gap, 0.0);
  ForceRow row;
  row.gap = gap;
  row.van_der_waals = approach.van_der_waals.force;
  row.capillary_approach = approach.capillary.force;
  row.capillary_retract = retract.capillary.force;
  row.electrostatic = approach.electrostatic.force + approach.double_layer.force;
  row.contact = approach.contact.force;
  row.total_approach = approach.Total().force;
  row.total_retract = retract.Total().force;
  return row;
}

std::vector<double> ParseGapList(std::string_view text, std::string_view option) {
  std::vector<double> gaps;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    gaps.push_back(common::ParseQuantityAs(item, common::dimensions::kLength, option));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return gaps;
}

std::vector<double> MakeGapRange(double from, double to, int points) {
  if (points < 1) throw common::ValidationError("--points (" + std::to_string(points) + ") must be >= 1");
  if (points == 1) {
    if (from != to) throw common::ValidationError("--points 1 needs --from equal to --to");
    return {from};
  }
  if (!(to > from)) {
    throw common::ValidationError("--to (" + FormatQuantity(to, "m") + ") must be > --from (" + FormatQuantity(from, "m") + ")");
  }
  std::vector<double> gaps(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) gaps[static_cast<std::size_t>(i)] = from + (to - from) * i / (points - 1);
  return gaps;
}

void WriteForcesCsv(std::ostream& out, const std::vector<ForceRow>& rows) {
  out << "gap_m,van_der_waals_N,capillary_approach_N,capillary_retract_N,electrostatic_N,contact_N,"
         "total_approach_N,total_retract_N\n";
  char line[512];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r.gap, r.van_der_waals,
                  r.capillary_approach, r.capillary_retract, r.electrostatic, r.contact, r.total_approach,
                  r.total_retract);
    out << line;
  }
}

}  // namespace nanoteleop::apps
