#include "assembly/delay_robustness_setup.h"


#include "assembly/scenario_lists.h"
#include "assembly/teleoperation_setup.h"
#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::assembly {
namespace {

constexpr common::NameTable<DelayEnvironment, 3> kEnvironmentNames = {{
    {DelayEnvironment::kFreeSpace, "free_space"},
    {DelayEnvironment::kHardContact, "hard_contact"},
    {DelayEnvironment::kJumpToContact, "jump_to_contact"},
}};

// The passivity methods carry the names of passivity.method, which each cell sets; local_model that of
// controller.force_feedback.
constexpr common::NameTable<DelayRobustnessMethod, 5> kMethodNames = {{
    {DelayRobustnessMethod::kObserver, "observer"},
    {DelayRobustnessMethod::kOnePort, "one_port"},
    {DelayRobustnessMethod::kTwoPort, "two_port"},
    {DelayRobustnessMethod::kWaveVariables, "wave_variables"},
    {DelayRobustnessMethod::kLocalModel, "local_model"},
}};

template <typename Enum, std::size_t N>
std::vector<std::string> Names(const common::NameTable<Enum, N>& table) {
  std::vector<std::string> names;
  for (const auto& [value, name] : table) names.emplace_back(name);
  return names;
}

constexpr const char* kSweptLinkKeys[] = {"delay", "loss_probability", "loss_burst_length"};

void CheckFixedKeys(const config::Scenario& scenario) {
  if (scenario.GetQuantityOrAuto("run.duration")) {
    scenario.Fail("run.duration", "must be auto for experiment.kind = delay_robustness (delay_robustness.duration "
                                  "sets each cell's duration)");
  }
  if (scenario.GetChoice("passivity.method") != "observer") {
    scenario.Fail("passivity.method", "must be observer (the default) for experiment.kind = delay_robustness "
                                      "(delay_robustness.methods sets each cell's)");
  }
  if (scenario.GetChoice("controller.force_feedback") != "measured") {
    scenario.Fail("controller.force_feedback", "must be measured (the default) for experiment.kind = "
                                               "delay_robustness (the method local_model sets it in its cells)");
  }
  if (scenario.GetText("operator.input") != "model") {
    scenario.Fail("operator.input", "must be model for experiment.kind = delay_robustness (each environment sets the "
                                    "operator's script)");
  }
  for (const char* direction : {"command", "feedback"}) {
    for (const char* name : kSweptLinkKeys) {
      const std::string key = std::string("link.") + direction + "." + name;
      if (scenario.GetQuantityOrAuto(key)) {
        scenario.Fail(key, "must be auto for experiment.kind = delay_robustness (the grid sets link." +
                               std::string(name) + " of both directions in every cell)");
      }
    }
  }
}

}  // namespace

std::string_view DelayEnvironmentName(DelayEnvironment environment) noexcept {
  return common::NameOf(kEnvironmentNames, environment);
}

DelayEnvironment ParseDelayEnvironment(std::string_view name) {
  return common::ParseName(kEnvironmentNames, "delay_robustness environment", name);
}

std::string_view DelayRobustnessMethodName(DelayRobustnessMethod method) noexcept {
  return common::NameOf(kMethodNames, method);
}

DelayRobustnessMethod ParseDelayRobustnessMethod(std::string_view name) {
  return common::ParseName(kMethodNames, "delay_robustness method", name);
}

DelayMethodRole RoleOf(DelayRobustnessMethod method) noexcept {
  switch (method) {
    case DelayRobustnessMethod::kOnePort:
      return DelayMethodRole::kOnePort;
    case DelayRobustnessMethod::kTwoPort:
    case DelayRobustnessMethod::kWaveVariables:
      return DelayMethodRole::kDelayedChannel;
    case DelayRobustnessMethod::kObserver:
    case DelayRobustnessMethod::kLocalModel:
      break;
  }
  return DelayMethodRole::kNone;
}

std::string_view DelayMethodRoleName(DelayMethodRole role) noexcept {
  switch (role) {
    case DelayMethodRole::kOnePort:
      return "one_port_baseline";
    case DelayMethodRole::kDelayedChannel:
      return "delayed_channel";
    case DelayMethodRole::kNone:
      break;
  }
  return "none";
}

bool IsControlled(DelayRobustnessMethod method) noexcept { return RoleOf(method) != DelayMethodRole::kNone; }

DelayRobustnessGrid BuildDelayRobustnessGrid(const config::Scenario& scenario) {
  CheckFixedKeys(scenario);
  DelayRobustnessGrid grid;
  grid.delays_s = ParseQuantityList(scenario, "delay_robustness.delays", "delay", common::dimensions::kTime);
  if (grid.delays_s.front() < 0.0) scenario.Fail("delay_robustness.delays", "delays must be >= 0");
  grid.loss_probabilities = ParseQuantityList(scenario, "delay_robustness.loss_probabilities", "loss probability",
                                              common::dimensions::kDimensionless);
  if (grid.loss_probabilities.front() < 0.0 || grid.loss_probabilities.back() >= 1.0) {
    scenario.Fail("delay_robustness.loss_probabilities", "loss probabilities must be in [0, 1)");
  }
  grid.loss_burst_length = scenario.GetQuantity("delay_robustness.loss_burst_length");
  if (grid.loss_burst_length < 1.0) {
    scenario.Fail("delay_robustness.loss_burst_length", "must be >= 1 (messages per burst)");
  }
  // With bursts (L > 1) the Gilbert–Elliott chain needs P(G→B) = p/(L(1 − p)) <= 1 for the largest p.
  const double p_max = grid.loss_probabilities.back();
  if (grid.loss_burst_length > 1.0 && grid.loss_burst_length < p_max / (1.0 - p_max)) {
    scenario.Fail("delay_robustness.loss_burst_length",
                  "must be 1 or >= p/(1 - p) = " + common::FormatQuantity(p_max / (1.0 - p_max), "") +
                      " for the largest of delay_robustness.loss_probabilities");
  }
  for (const std::string& name : ParseNameList(scenario, "delay_robustness.environments", "environment",
                                               Names(kEnvironmentNames))) {
    grid.environments.push_back(ParseDelayEnvironment(name));
  }
  for (const std::string& name :
       ParseNameList(scenario, "delay_robustness.methods", "method", Names(kMethodNames))) {
    grid.methods.push_back(ParseDelayRobustnessMethod(name));
  }
  grid.window_s = scenario.GetQuantity("delay_robustness.window");
  grid.cell_duration_s = scenario.GetQuantity("delay_robustness.duration");
  if (grid.cell_duration_s < kDelayRobustnessHoldStart_s + 2.0 * grid.window_s) {
    scenario.Fail("delay_robustness.duration",
                  "must be >= 2.5 s + 2·delay_robustness.window (" + scenario.GetRawText("delay_robustness.window") +
                      "): the scripts hold from 2.5 s, and the early and the late window of that hold must not "
                      "overlap");
  }
  grid.energy_tolerance_J = scenario.GetQuantity("delay_robustness.energy_tolerance");
  grid.max_growth_ratio = scenario.GetQuantity("delay_robustness.max_growth_ratio");
  grid.amplitude_floor_m = scenario.GetQuantity("delay_robustness.amplitude_floor");
  grid.hard_contact_stiffness = scenario.GetQuantity("delay_robustness.hard_contact_stiffness");
  grid.free_space_clearance_m = scenario.GetQuantity("delay_robustness.free_space_clearance");
  return grid;
}

std::string DescribeDelayRobustnessCell(const DelayRobustnessCell& cell) {
  return "delay_robustness cell " + std::string(DelayEnvironmentName(cell.environment)) + ", " +
         std::string(DelayRobustnessMethodName(cell.method)) + ", delay " + ExactNumberText(cell.delay_s) + " s, loss " +
         ExactNumberText(cell.loss_probability);
}

session::SessionParams BuildDelayRobustnessCellParams(const config::Scenario& scenario, const DelayRobustnessGrid& grid,
                                                      const DelayRobustnessCell& cell) {
  config::Scenario cell_scenario = scenario;
  cell_scenario.ApplySet("link.delay=" + ExactNumberText(cell.delay_s) + " s");
  cell_scenario.ApplySet("link.loss_probability=" + ExactNumberText(cell.loss_probability));
  cell_scenario.ApplySet("link.loss_burst_length=" + ExactNumberText(grid.loss_burst_length));
  cell_scenario.ApplySet("run.duration=" + ExactNumberText(grid.cell_duration_s) + " s");
  cell_scenario.ApplySet("operator.touch.press_hold=" + ExactNumberText(grid.cell_duration_s - kDelayRobustnessHoldStart_s) +
                         " s");
  cell_scenario.ApplySet("operator.touch.retract_strokes=0");
  if (cell.method == DelayRobustnessMethod::kLocalModel) {
    cell_scenario.ApplySet("controller.force_feedback=local_model");  // with the observer only
  } else {
    cell_scenario.ApplySet("passivity.method=" + std::string(DelayRobustnessMethodName(cell.method)));
  }
  if (cell.environment == DelayEnvironment::kHardContact) {
    cell_scenario.ApplySet("cantilever.stiffness=" + ExactNumberText(grid.hard_contact_stiffness) + " N/m");
  }
  session::SessionParams params;
  try {
    params = BuildTeleoperationSetup(cell_scenario).params;
    params.passivity_tolerance_J = grid.energy_tolerance_J;
    if (cell.environment == DelayEnvironment::kFreeSpace) {
      const Eigen::Vector3d start = params.intention.Sample(0.0).position;
      const Eigen::Vector3d stroke(scenario.GetQuantity("operator.touch.lateral_offset"), 0.0, -0.030);
      teleop::IntentionScript script(start);
      script.Hold(0.2);
      script.Approach(start + stroke, 0.8);
      script.Retract(start, kDelayRobustnessHoldStart_s - 1.0);
      script.Hold(grid.cell_duration_s - kDelayRobustnessHoldStart_s);
      params.intention = std::move(script);
      params.master.clutch.clear();
      params.initial_p_ST.z() = grid.free_space_clearance_m;
    }
    params.ValidateOrThrow();
  } catch (const common::ValidationError& error) {
    throw config::ScenarioError(DescribeDelayRobustnessCell(cell) + ": " + error.what());
  }
  scenario.AdoptReadsOf(cell_scenario);
  return params;
}

}  // namespace nanoteleop::assembly
