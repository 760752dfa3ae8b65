#include "assembly/teleoperation_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>
#include <utility>

#include "assembly/quantity_pairs.h"
#include "assembly/scenario_errors.h"
#include "assembly/scenario_lists.h"
#include "common/csv_table.h"
#include "common/error.h"
#include "common/physical_constants.h"
#include "common/quantity.h"
#include "common/text.h"
#include "common/validation.h"
#include "session/touch_scenario.h"
#include "teleop/master_control.h"

namespace nanoteleop::assembly {
namespace {

constexpr long kMaxRetractStrokes = 1000;
constexpr long kMaxWatchdogPeriods = 1000000;  // keeps N·T of any loop rate representable and N an int

// The keys of the session fields whose validation rules the schema's rules do not already imply.
constexpr FieldKey kSessionFieldKeys[] = {
    {"session.loop_rate_hz", "loop.rate"},
    {"session.passivity_method", "passivity.method"},
};

teleop::ForceFilterParams FirstOrderFilter(double cutoff_hz, double dt) {
  teleop::ForceFilterParams filter;
  filter.kind = teleop::ForceFilterKind::kFirstOrder;
  filter.low_pass.cutoff_hz = cutoff_hz;
  filter.low_pass.sample_period_s = dt;
  return filter;
}

teleop::ControllerConfig BuildController(const config::Scenario& scenario, double dt) {
  teleop::ControllerConfig controller;
  controller.kind = teleop::ParseControllerKind(scenario.GetChoice("controller.architecture"));
  const teleop::ForceFilterParams filter = FirstOrderFilter(scenario.GetQuantity("controller.force_filter_cutoff"), dt);
  const Eigen::Vector3d pd_stiffness = Eigen::Vector3d::Constant(scenario.GetQuantity("controller.master_pd_stiffness"));
  const Eigen::Vector3d pd_damping = Eigen::Vector3d::Constant(scenario.GetQuantity("controller.master_pd_damping"));
  controller.force_reflecting.virtual_damping =
      Eigen::Vector3d::Constant(scenario.GetQuantity("controller.virtual_damping"));
  controller.force_reflecting.force_filter = filter;
  controller.position_position.master_stiffness = pd_stiffness;
  controller.position_position.master_damping = pd_damping;
  auto& four = controller.four_channel;
  four.master_mass = Eigen::Vector3d::Constant(scenario.GetQuantity("master.mass"));
  four.master_damping = Eigen::Vector3d::Constant(scenario.GetQuantity("master.damping"));
  four.master_pd_stiffness = pd_stiffness;
  four.master_pd_damping = pd_damping;
  four.sample_period_s = dt;
  four.force_filter = filter;
  controller.virtual_coupling.coupling_stiffness =
      Eigen::Vector3d::Constant(scenario.GetQuantity("controller.coupling_stiffness"));
  controller.virtual_coupling.coupling_damping =
      Eigen::Vector3d::Constant(scenario.GetQuantity("controller.coupling_damping"));
  controller.virtual_coupling.force_filter = filter;
  return controller;
}

// The key that sets `name` of the link direction `direction`: its override link.<direction>.<name> when given
// (not auto), else the shared link.<name>.
std::string LinkKey(const config::Scenario& scenario, std::string_view direction, std::string_view name) {
  std::string override_key = "link." + std::string(direction) + "." + std::string(name);
  if (scenario.GetRawText(override_key) != "auto") return override_key;
  return "link." + std::string(name);
}

teleop::LinkDirectionParams BuildLinkDirection(const config::Scenario& scenario, std::string_view direction) {
  const auto quantity = [&](std::string_view name) { return scenario.GetQuantity(LinkKey(scenario, direction, name)); };
  teleop::LinkDirectionParams link;
  link.delay_s = quantity("delay");
  link.jitter_s = quantity("jitter");
  link.loss_probability = quantity("loss_probability");
  link.loss_burst_length = quantity("loss_burst_length");
  link.reorder_probability = quantity("reorder_probability");
  link.duplicate_probability = quantity("duplicate_probability");
  const std::string jitter_key = LinkKey(scenario, direction, "jitter");
  const std::string delay_key = LinkKey(scenario, direction, "delay");
  const std::string on = " on the " + std::string(direction) + " link";
  if (link.jitter_s > link.delay_s) {
    scenario.Fail(jitter_key, "must be <= " + delay_key + " (" + scenario.GetRawText(delay_key) + ")" + on +
                                  ": a delay cannot be negative");
  }
  const std::string loss_key = LinkKey(scenario, direction, "loss_probability");
  if (link.loss_probability >= 1.0) scenario.Fail(loss_key, "must be < 1 (a link that loses everything)");
  const std::string burst_key = LinkKey(scenario, direction, "loss_burst_length");
  if (link.loss_burst_length < 1.0) scenario.Fail(burst_key, "must be >= 1 (messages per burst)");
  const double min_burst = link.loss_probability / (1.0 - link.loss_probability);
  // With bursts (L > 1) the Gilbert–Elliott chain needs P(G→B) = p/(L(1 − p)) <= 1; L = 1 is Bernoulli.
  if (link.loss_burst_length > 1.0 && link.loss_burst_length < min_burst) {
    scenario.Fail(burst_key, "must be >= p/(1 - p) = " + common::FormatQuantity(min_burst, "") + " for " + loss_key +
                                 " p = " + scenario.GetRawText(loss_key) + on);
  }
  const std::string outages_key = LinkKey(scenario, direction, "outages");
  if (scenario.GetText(outages_key) != "none") {
    for (const auto& [start, duration] : ParseQuantityPairs(
             scenario, outages_key, common::dimensions::kTime,
             {"outage", "two times \"start duration\", e.g. \"1 s 0.2 s\""})) {
      const std::string label = "outage " + std::to_string(link.outages.size() + 1);
      if (start < 0.0) scenario.Fail(outages_key, label + " must start at a time >= 0");
      if (duration <= 0.0) scenario.Fail(outages_key, label + " must last a time > 0");
      link.outages.push_back({start, duration});
    }
    if (link.outages.size() > teleop::kMaxLinkOutages) {
      scenario.Fail(outages_key, "has " + std::to_string(link.outages.size()) + " outages; at most " +
                                     std::to_string(teleop::kMaxLinkOutages) +
                                     " (a longer schedule is a loss process: use loss_probability and "
                                     "loss_burst_length)");
    }
  }
  return link;
}

// The slave side of the force-driven laws (docs/models.md §9.3(b)–(d); session/slave_side.h step 2b): the stage's
// admittance from slave.force_control.*, and the servo gains K_s, B_s the slave closes. Position–position and
// virtual coupling take them from their master-side coupling at the session's scales, K_s = K/(α_f·α_p),
// B_s = B/(α_f·α_p), so that the coupling is one spring–damper seen at both scales (force scale α_f, controller.h
// (b), (d)); four-channel likewise sets its C_s from C_m, and models Ẑ_s as this stage (m_s, b_s); with
// controller.acceleration_estimate = observer the stage's disturbance observer runs at controller.observer_bandwidth.
void ConfigureForceDrivenSlave(const config::Scenario& scenario, session::SessionParams* params) {
  session::ForceControlParams& force_control = params->slave.force_control;
  force_control.damping = scenario.GetQuantity("slave.force_control.damping");
  force_control.bandwidth_hz = scenario.GetQuantity("slave.force_control.bandwidth");
  force_control.max_force = scenario.GetQuantity("slave.force_control.max_force");
  teleop::ControllerConfig& controller = params->controller;
  const Eigen::Vector3d impedance_scale = params->scaling.scale_factors.ImpedanceScale();
  const auto servo_from_coupling = [&](const Eigen::Vector3d& stiffness, const Eigen::Vector3d& damping) {
    force_control.servo_stiffness = stiffness.cwiseQuotient(impedance_scale);
    force_control.servo_damping = damping.cwiseQuotient(impedance_scale);
  };
  switch (controller.kind) {
    case teleop::ControllerKind::kForceReflecting:
      force_control.enabled = false;
      return;
    case teleop::ControllerKind::kPositionPosition: {
      teleop::PositionPositionParams& pp = controller.position_position;
      servo_from_coupling(pp.master_stiffness, pp.master_damping);
      pp.slave_stiffness = force_control.servo_stiffness;
      pp.slave_damping = force_control.servo_damping;
      break;
    }
    case teleop::ControllerKind::kFourChannel: {
      teleop::FourChannelParams& four = controller.four_channel;
      four.slave_mass = Eigen::Vector3d::Constant(force_control.damping / (2 * common::kPi * force_control.bandwidth_hz));
      four.slave_damping = Eigen::Vector3d::Constant(force_control.damping);
      servo_from_coupling(four.master_pd_stiffness, four.master_pd_damping);
      four.slave_pd_stiffness = force_control.servo_stiffness;
      four.slave_pd_damping = force_control.servo_damping;
      four.acceleration_estimate = teleop::ParseAccelerationEstimate(scenario.GetChoice("controller.acceleration_estimate"));
      if (four.acceleration_estimate == teleop::AccelerationEstimate::kObserver) {
        force_control.observer_bandwidth_hz = scenario.GetQuantity("controller.observer_bandwidth");
      }
      break;
    }
    case teleop::ControllerKind::kVirtualCoupling:
      servo_from_coupling(controller.virtual_coupling.coupling_stiffness, controller.virtual_coupling.coupling_damping);
      break;
  }
  force_control.enabled = true;
}

// controller.force_feedback and, with local_model, the controller.local_model.* keys (docs/models.md §10.7).
void ConfigureForceFeedback(const config::Scenario& scenario, session::SessionParams* params) {
  constexpr const char* kKey = "controller.force_feedback";
  params->force_feedback = teleop::ParseForceFeedbackSource(scenario.GetChoice(kKey), kKey);
  if (params->force_feedback != teleop::ForceFeedbackSource::kLocalModel) return;
  if (params->controller.kind == teleop::ControllerKind::kPositionPosition) {
    scenario.Fail(kKey, "needs a controller.architecture that reads the tip force (force_reflecting, four_channel, "
                        "virtual_coupling); position_position reads none");
  }
  if (params->passivity_method == teleop::PassivityMethod::kWaveVariables) {
    scenario.Fail(kKey, "is not used with passivity.method = wave_variables (the returning wave, not the tip force, "
                        "sets the master force); use measured");
  }
  constexpr const char* kRateKey = "controller.local_model.rate";
  const std::optional<double> rate = scenario.GetQuantityOrAuto(kRateKey);
  if (rate) {
    const double divider = params->loop_rate_hz / *rate;
    if (*rate > params->loop_rate_hz || std::abs(divider - std::round(divider)) > 1e-9 * divider) {
      scenario.Fail(kRateKey, "must be <= loop.rate (" + scenario.GetRawText("loop.rate") +
                                  ") and divide it (loop.rate/rate an integer)");
    }
    params->local_model.rate_hz = *rate;
  }
  params->local_model.time_constant_s = scenario.GetQuantity("controller.local_model.time_constant");
  params->local_model.min_position_spread_m = scenario.GetQuantity("controller.local_model.min_position_spread");
}

// An operator input file (docs/operator_input.md): its time column and either the hand force or the hand position,
// checked row by row. Throws config::ScenarioError on operator.input naming the file, row and column.
struct OperatorInput {
  std::vector<double> time_s;
  std::vector<Eigen::Vector3d> values;  // N (hand force) or m (hand position), in M
  bool positions = false;               // true: hand_position_*_m
};

OperatorInput ReadOperatorInput(const config::Scenario& scenario, double loop_rate_hz) {
  constexpr const char* kKey = "operator.input";
  static constexpr const char* kForceColumns[] = {"hand_force_x_N", "hand_force_y_N", "hand_force_z_N"};
  static constexpr const char* kPositionColumns[] = {"hand_position_x_m", "hand_position_y_m", "hand_position_z_m"};
  constexpr const char* kNeeds =
      "needs time_s and either hand_force_x_N, hand_force_y_N, hand_force_z_N or hand_position_x_m, "
      "hand_position_y_m, hand_position_z_m";
  const std::string& path = scenario.GetText(kKey);
  common::CsvTable table;
  try {
    table = common::ReadCsvTable(path);
  } catch (const common::Error& error) {
    scenario.Fail(kKey, error.what());
  }
  const auto has_any = [&](const char* const (&names)[3]) {
    return table.Find(names[0]) || table.Find(names[1]) || table.Find(names[2]);
  };
  const bool forces = has_any(kForceColumns), positions = has_any(kPositionColumns);
  if (forces && positions) {
    scenario.Fail(kKey, path + ": has both hand force and hand position columns (columns: " + table.ColumnList() +
                            "); give one of them");
  }
  const char* const(&names)[3] = positions ? kPositionColumns : kForceColumns;
  const auto column = [&](const char* name) {
    const std::optional<std::size_t> index = table.Find(name);
    if (!index) {
      scenario.Fail(kKey, path + ": has no column " + std::string(name) + " (columns: " + table.ColumnList() + "; " +
                              kNeeds + ")");
    }
    return &table.numeric[*index];
  };
  const std::vector<double>& time = *column("time_s");
  const std::vector<double>* value[3] = {column(names[0]), column(names[1]), column(names[2])};
  if (table.rows() < 2) scenario.Fail(kKey, path + ": needs at least two rows (has " + std::to_string(table.rows()) + ")");
  OperatorInput input;
  input.positions = positions;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const std::string at = path + " row " + std::to_string(row + 1) + ": ";
    if (!std::isfinite(time[row])) scenario.Fail(kKey, at + "time_s must be a finite number");
    if (row == 0 && time[row] != 0.0) scenario.Fail(kKey, at + "time_s must start at 0");
    if (row > 0 && time[row] <= time[row - 1]) scenario.Fail(kKey, at + "time_s must increase from row to row");
    for (int axis = 0; axis < 3; ++axis) {
      if (!std::isfinite((*value[axis])[row])) scenario.Fail(kKey, at + names[axis] + " must be a finite number");
    }
    input.values.emplace_back((*value[0])[row], (*value[1])[row], (*value[2])[row]);
  }
  // The file's last time sets the run's tick count (and the size of a drive table): bounded like every run's.
  constexpr double kMaxTicks = 1e8;
  if (time.back() * loop_rate_hz > kMaxTicks) {
    char last[32];
    std::snprintf(last, sizeof last, "%g s", time.back());
    scenario.Fail(kKey, path + ": its last time_s (" + last +
                            ") gives more than 1e8 ticks at loop.rate; shorten the file or lower loop.rate");
  }
  input.time_s = time;
  return input;
}

// The hand force of `input` at every tick start n·T up to its last row, linearly interpolated.
std::vector<Eigen::Vector3d> DriveForceAtTicks(const OperatorInput& input, double loop_rate_hz) {
  const std::vector<double>& time = input.time_s;
  const double dt = 1.0 / loop_rate_hz;
  const auto ticks = static_cast<std::size_t>(std::floor(time.back() * loop_rate_hz + 1e-9)) + 1;
  std::vector<Eigen::Vector3d> drive;
  drive.reserve(ticks);
  std::size_t row = 0;
  for (std::size_t n = 0; n < ticks; ++n) {
    const double t = static_cast<double>(n) * dt;
    while (row + 2 < time.size() && time[row + 1] <= t) ++row;
    const double w = std::clamp((t - time[row]) / (time[row + 1] - time[row]), 0.0, 1.0);
    drive.push_back((1.0 - w) * input.values[row] + w * input.values[row + 1]);
  }
  return drive;
}

// The safety keys (docs/safety.md); with safety.enabled false none of the others is read.
void ConfigureSafety(const config::Scenario& scenario, session::SessionParams* params) {
  session::SafetyParams& safety = params->safety;
  safety.enabled = scenario.GetBoolean("safety.enabled");
  if (!safety.enabled) return;
  const long periods = scenario.GetInteger("safety.watchdog_periods");
  if (periods > kMaxWatchdogPeriods) {
    scenario.Fail("safety.watchdog_periods", "must be <= " + std::to_string(kMaxWatchdogPeriods));
  }
  safety.watchdog_periods = static_cast<int>(periods);
  safety.retract_distance = scenario.GetQuantity("safety.retract_distance");
  safety.retract_speed = scenario.GetQuantity("safety.retract_speed");
  safety.rejoin_force = scenario.GetQuantity("safety.rejoin_force");
  safety.rejoin_quiet_time = scenario.GetQuantity("safety.rejoin_quiet_time");
  if (scenario.GetText("safety.re_enable_at") != "none") {
    safety.re_enable_at =
        ParseQuantityList(scenario, "safety.re_enable_at", "re-enable time", common::dimensions::kTime);
    if (safety.re_enable_at.front() < 0.0) scenario.Fail("safety.re_enable_at", "must list times >= 0");
  }
  if (scenario.GetText("safety.emergency_stop_at") != "none") {
    safety.emergency_stop_at =
        ParseQuantityList(scenario, "safety.emergency_stop_at", "emergency stop time", common::dimensions::kTime);
    if (safety.emergency_stop_at.front() < 0.0) scenario.Fail("safety.emergency_stop_at", "must list times >= 0");
  }
}

// scaling.clutch_toggle_at as clutch intervals: toggles 2k and 2k+1 open and close the k-th; an odd count leaves the
// last one open to the end of any run.
std::vector<session::ClutchInterval> ClutchFromToggles(const config::Scenario& scenario) {
  const std::vector<double> toggles =
      ParseQuantityList(scenario, "scaling.clutch_toggle_at", "clutch toggle time", common::dimensions::kTime);
  if (toggles.front() < 0.0) scenario.Fail("scaling.clutch_toggle_at", "must list times >= 0");
  std::vector<session::ClutchInterval> clutch;
  for (std::size_t i = 0; i < toggles.size(); i += 2) {
    const double close_s = i + 1 < toggles.size() ? toggles[i + 1] : std::numeric_limits<double>::max();
    clutch.push_back(session::ClutchInterval{toggles[i], close_s});
  }
  return clutch;
}

TeleoperationSetup BuildTeleoperationOrThrow(const config::Scenario& scenario) {
  TeleoperationSetup setup;
  setup.slave = BuildSlaveSetup(scenario);
  session::SessionParams& params = setup.params;
  params = BuildClosedLoopParams(scenario, setup.slave);

  session::TouchScriptParams script;
  script.initial_stage_height = params.initial_p_ST.z();
  script.position_scale_z = params.scaling.scale_factors.slave_meters_per_master_meter.z();
  script.felt_stiffness =
      params.scaling.scale_factors.ImpedanceScale().z() * params.slave.slave.cantilever.stiffness;
  script.press_force = scenario.GetQuantity("operator.touch.press_force");
  script.press_hold = scenario.GetQuantity("operator.touch.press_hold");
  script.lateral_offset = scenario.GetQuantity("operator.touch.lateral_offset");
  const long strokes = scenario.GetInteger("operator.touch.retract_strokes");
  if (strokes > kMaxRetractStrokes) {
    scenario.Fail("operator.touch.retract_strokes", "must be <= " + std::to_string(kMaxRetractStrokes));
  }
  script.retract_strokes = static_cast<int>(strokes);
  script.stroke_duration = scenario.GetQuantity("operator.touch.stroke_duration");
  session::TouchScript touch = session::MakeTouchScript(script);
  params.intention = std::move(touch.intention);
  params.master.clutch = std::move(touch.clutch);

  params.duration_s = scenario.GetQuantityOrAuto("run.duration").value_or(0.0);
  setup.duration_s = params.duration_s > 0.0 ? params.duration_s : params.intention.duration();
  if (scenario.GetText("operator.input") != "model") {
    // The file drives the run with the clutch engaged and ends it at its last row: a hand force drives the handle
    // in place of the operator model; a hand position is the operator model's intention.
    const OperatorInput input = ReadOperatorInput(scenario, params.loop_rate_hz);
    params.master.clutch.clear();
    double input_s = 0.0;
    if (input.positions) {
      params.intention = teleop::IntentionScript(input.values.front());
      params.intention.FollowSamples(input.time_s, input.values);
      // As for a force file: the last tick is the one at the last row's time.
      input_s = (std::floor(input.time_s.back() * params.loop_rate_hz + 1e-9) + 1.0) / params.loop_rate_hz;
    } else {
      params.master.recorded_operator_drive_force = DriveForceAtTicks(input, params.loop_rate_hz);
      input_s = static_cast<double>(params.master.recorded_operator_drive_force.size()) / params.loop_rate_hz;
    }
    if (params.duration_s <= 0.0 || params.duration_s > input_s) params.duration_s = input_s;
    setup.duration_s = params.duration_s;
  }
  if (scenario.GetText("scaling.clutch_toggle_at") != "none") {
    params.master.clutch = ClutchFromToggles(scenario);
  }
  params.ValidateOrThrow();
  return setup;
}

}  // namespace

session::SessionParams BuildClosedLoopParams(const config::Scenario& scenario, const SlaveSetup& slave) {
  session::SessionParams params;
  params.loop_rate_hz = scenario.GetQuantity("loop.rate");
  params.seed = static_cast<std::uint64_t>(scenario.GetInteger("run.seed"));
  const double alpha_p = scenario.GetQuantity("scaling.position");
  const double alpha_p_lateral = scenario.GetQuantity("scaling.position_lateral");
  scaling::ScaleFactors& scales = params.scaling.scale_factors;
  scales.slave_meters_per_master_meter = Eigen::Vector3d(alpha_p_lateral, alpha_p_lateral, alpha_p);
  scales.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(scenario.GetQuantity("scaling.force"));

  // The slave is the scenario's: tip, sample, interaction, cantilever, z piezo (the sensor is calibrated with k_c).
  params.slave.model = slave.kind;
  params.slave.slave = slave.slave;
  params.slave.sensor.normal_spring_constant = slave.slave.cantilever.stiffness;

  teleop::HapticDevice3Params device;
  device.mass = scenario.GetQuantity("master.mass");
  device.damping = scenario.GetQuantity("master.damping");
  device.max_force = scenario.GetQuantity("master.max_force");
  device.coulomb_friction = scenario.GetQuantity("master.coulomb_friction");
  device.encoder_resolution = scenario.GetQuantity("master.encoder_resolution");
  params.master.device = device;
  const double continuous_force = scenario.GetQuantity("master.continuous_force");
  if (continuous_force > device.max_force) {
    scenario.Fail("master.continuous_force",
                  "must be <= master.max_force (" + scenario.GetRawText("master.max_force") + ")");
  }
  params.master.thermal_limit = teleop::ThermalForceLimitParams{
      device.max_force, continuous_force, scenario.GetQuantity("master.thermal_time_constant")};
  teleop::MasterControlParams& control = params.master.control;
  control.mode = teleop::ParseMasterControlMode(scenario.GetChoice("master.control_mode"));
  if (control.mode == teleop::MasterControlMode::kClosedLoopImpedance) {
    control.force_gain = scenario.GetQuantity("master.force_gain");
  } else if (control.mode == teleop::MasterControlMode::kClosedLoopAdmittance) {
    control.virtual_mass = scenario.GetQuantity("master.admittance.virtual_mass");
    control.virtual_damping = scenario.GetQuantity("master.admittance.virtual_damping");
    control.inner_stiffness = scenario.GetQuantity("master.admittance.inner_stiffness");
    control.inner_damping = scenario.GetQuantity("master.admittance.inner_damping");
  }
  // A closed-loop mode reads the hand force: the device has a handle force sensor.
  params.master.handle_force_sensor = control.mode != teleop::MasterControlMode::kOpenLoopImpedance;
  teleop::HumanOperatorParams& human = params.master.human;
  human.arm_mass = scenario.GetQuantity("operator.mass");
  human.arm_damping = scenario.GetQuantity("operator.damping");
  human.arm_stiffness = scenario.GetQuantity("operator.stiffness");
  params.controller = BuildController(scenario, 1.0 / params.loop_rate_hz);
  params.passivity_method = teleop::ParsePassivityMethod(scenario.GetChoice("passivity.method"));
  params.passivity.max_damping = Eigen::Vector3d::Constant(scenario.GetQuantity("passivity.max_damping"));
  params.passivity.min_velocity = scenario.GetQuantity("passivity.min_velocity");
  params.wave_impedance = scenario.GetQuantity("passivity.wave_impedance");
  if (params.passivity_method == teleop::PassivityMethod::kWaveVariables &&
      params.controller.kind != teleop::ControllerKind::kForceReflecting) {
    scenario.Fail("passivity.method", "wave_variables needs controller.architecture = force_reflecting (position "
                                      "forward, force back), not " + scenario.GetChoice("controller.architecture"));
  }
  params.link.command = BuildLinkDirection(scenario, "command");
  params.link.feedback = BuildLinkDirection(scenario, "feedback");
  const std::string& link_seed = scenario.GetText("link.seed");
  if (link_seed != "auto") {
    const std::optional<long> seed = common::ParseInteger(link_seed);
    if (!seed || *seed < 0) scenario.Fail("link.seed", "must be auto or an integer >= 0");
    params.link_seed = static_cast<std::uint64_t>(*seed);
  }
  ConfigureForceDrivenSlave(scenario, &params);
  ConfigureForceFeedback(scenario, &params);
  ConfigureSafety(scenario, &params);
  return params;
}

std::vector<std::string> CalcForceFeedbackWarnings(const session::SessionParams& params) {
  if (params.force_feedback != teleop::ForceFeedbackSource::kLocalModel) return {};
  const teleop::LocalForceModelParams model = session::MakeSessionLocalModelParams(params);
  const Eigen::Vector3d felt =
      params.scaling.scale_factors.ImpedanceScale().cwiseProduct(model.max_gradient);
  const double damping = std::visit(
      [](const auto& device) {
        if constexpr (std::is_same_v<std::decay_t<decltype(device)>, teleop::HapticDevice3Params>) {
          return device.damping;
        } else {
          return device.cartesian.damping;
        }
      },
      params.master.device);
  const double bound = 2.0 * damping * params.loop_rate_hz;
  if (felt.maxCoeff() <= bound) return {};
  return {"controller.force_feedback = local_model: the rendered model stiffness can reach α_f·α_p·k_c = " +
          common::FormatQuantity(felt.maxCoeff(), "N/m") + ", above the Colgate–Schenkel bound 2·b_m/T = " +
          common::FormatQuantity(bound, "N/m") + " of master.damping at loop.rate (docs/models.md §10.2): the rendered "
          "contact can be active; raise master.damping or loop.rate, or lower scaling.force or scaling.position"};
}

TeleoperationSetup BuildTeleoperationSetup(const config::Scenario& scenario) {
  return AsScenarioError(scenario, [&] { return BuildTeleoperationOrThrow(scenario); }, kSessionFieldKeys);
}

}  // namespace nanoteleop::assembly
