#include "assembly/stability_map_setup.h"

#include <cmath>

#include "assembly/scenario_lists.h"
#include "assembly/teleoperation_setup.h"

namespace nanoteleop::assembly {
namespace {

constexpr long kMaxAxisCount = 100;

void CheckRunDuration(const config::Scenario& scenario) {
  if (scenario.GetQuantityOrAuto("run.duration")) {
    scenario.Fail("run.duration", "must be auto for experiment.kind = stability_map (stability_map.duration sets "
                                  "each cell's duration)");
  }
}

std::vector<std::string> ParseControllers(const config::Scenario& scenario) {
  std::vector<std::string> known;
  for (const auto& spec : scenario.schema()) {
    if (spec.key == "controller.architecture") known = spec.choices;
  }
  return ParseNameList(scenario, "stability_map.controllers", "controller", known);
}

std::vector<double> LogSpaced(const config::Scenario& scenario, const std::string& prefix) {
  const double min = scenario.GetQuantity(prefix + "_min");
  const double max = scenario.GetQuantity(prefix + "_max");
  const long count = scenario.GetInteger(prefix + "_count");
  if (!(max >= min)) scenario.Fail(prefix + "_max", "must be >= " + prefix + "_min");
  if (count > kMaxAxisCount) scenario.Fail(prefix + "_count", "must be <= " + std::to_string(kMaxAxisCount));
  std::vector<double> values;
  for (long k = 0; k < count; ++k) {
    values.push_back(count == 1       ? min
                     : k == count - 1 ? max
                                      : min * std::pow(max / min, static_cast<double>(k) / (count - 1)));
  }
  return values;
}

}  // namespace

StabilityMapGrid BuildStabilityMapGrid(const config::Scenario& scenario) {
  CheckRunDuration(scenario);
  StabilityMapGrid grid;
  grid.controllers = ParseControllers(scenario);
  grid.force_scales = LogSpaced(scenario, "stability_map.force_scale");
  grid.position_scales = LogSpaced(scenario, "stability_map.position_scale");
  grid.cell_duration_s = scenario.GetQuantity("stability_map.duration");
  grid.passivity_tolerance_J = scenario.GetQuantity("stability_map.passivity_tolerance");
  return grid;
}

config::Scenario MakeStabilityMapCellScenario(const config::Scenario& scenario, const std::string& controller,
                                              double alpha_f, double alpha_p, double duration_s) {
  const double lateral_ratio =
      scenario.GetQuantity("scaling.position_lateral") / scenario.GetQuantity("scaling.position");
  config::Scenario cell = scenario;
  cell.ApplySet("controller.architecture=" + controller);
  cell.ApplySet("scaling.force=" + ExactNumberText(alpha_f));
  cell.ApplySet("scaling.position=" + ExactNumberText(alpha_p));
  cell.ApplySet("scaling.position_lateral=" + ExactNumberText(alpha_p * lateral_ratio));
  cell.ApplySet("run.duration=" + ExactNumberText(duration_s) + " s");
  return cell;
}

std::string DescribeStabilityMapCell(const std::string& controller, double alpha_f, double alpha_p) {
  return "stability_map cell " + controller + ", α_f = " + ExactNumberText(alpha_f) +
         ", α_p = " + ExactNumberText(alpha_p);
}

session::SessionParams BuildStabilityMapCellParams(const config::Scenario& cell, const StabilityMapGrid& grid) {
  session::SessionParams params = BuildTeleoperationSetup(cell).params;
  params.passivity_tolerance_J = grid.passivity_tolerance_J;
  return params;
}

}  // namespace nanoteleop::assembly
