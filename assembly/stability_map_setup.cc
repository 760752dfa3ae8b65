#include "assembly/stability_map_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "assembly/teleoperation_setup.h"
#include "common/text.h"

namespace nanoteleop::assembly {
namespace {

constexpr long kMaxAxisCount = 100;

std::string Number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void CheckRunDuration(const config::Scenario& scenario) {
  if (scenario.GetQuantityOrAuto("run.duration")) {
    scenario.Fail("run.duration", "must be auto for experiment.kind = stability_map (stability_map.duration sets "
                                  "each cell's duration)");
  }
}

std::vector<std::string> ParseControllers(const config::Scenario& scenario) {
  const char* key = "stability_map.controllers";
  const std::vector<std::string>* known = nullptr;
  for (const auto& spec : scenario.schema()) {
    if (spec.key == "controller.architecture") known = &spec.choices;
  }
  std::vector<std::string> names;
  std::stringstream stream(scenario.GetText(key));
  for (std::string item; std::getline(stream, item, ',');) {
    const std::string name(common::Trim(item));
    if (name.empty()) scenario.Fail(key, "must be a comma-separated list of controller names without empty entries");
    if (known && std::find(known->begin(), known->end(), name) == known->end()) {
      std::string expected;
      for (std::size_t i = 0; i < known->size(); ++i) expected += (i ? ", " : "") + (*known)[i];
      scenario.Fail(key, "names an unknown controller '" + name + "' (expected some of " + expected + ")");
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      scenario.Fail(key, "names the controller '" + name + "' twice");
    }
    names.push_back(name);
  }
  if (names.empty()) scenario.Fail(key, "must name at least one controller");
  return names;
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
  cell.ApplySet("scaling.force=" + Number(alpha_f));
  cell.ApplySet("scaling.position=" + Number(alpha_p));
  cell.ApplySet("scaling.position_lateral=" + Number(alpha_p * lateral_ratio));
  cell.ApplySet("run.duration=" + Number(duration_s) + " s");
  return cell;
}

std::string DescribeStabilityMapCell(const std::string& controller, double alpha_f, double alpha_p) {
  return "stability_map cell " + controller + ", α_f = " + Number(alpha_f) + ", α_p = " + Number(alpha_p);
}

session::SessionParams BuildStabilityMapCellParams(const config::Scenario& cell, const StabilityMapGrid& grid) {
  session::SessionParams params = BuildTeleoperationSetup(cell).params;
  params.passivity_tolerance_J = grid.passivity_tolerance_J;
  return params;
}

}  // namespace nanoteleop::assembly
