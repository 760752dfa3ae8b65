#include "session/master_side.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "common/validation.h"
#include "teleop/human_operator.h"
#include "teleop/intention.h"
#include "teleop/master_control.h"

namespace nanoteleop::session {

namespace {

teleop::MasterControlParams ControlParams(const SessionParams& params) {
  teleop::MasterControlParams control = params.master.control;
  control.sample_period_s = 1.0 / params.loop_rate_hz;
  return control;
}

teleop::ControllerConfig PrepareControllerConfig(const SessionParams& params, const Eigen::Vector3d& anchor,
                                                 double dt) {
  teleop::ControllerConfig config = params.controller;
  const scaling::ScaleFactors& scales = params.scaling.scale_factors;
  for (teleop::BilateralCommonParams* common :
       {&config.force_reflecting.common, &config.position_position.common, &config.four_channel.common,
        &config.virtual_coupling.common}) {
    common->scales = scales;
    common->p_ST_offset = anchor;
  }
  config.force_reflecting.force_filter.low_pass.sample_period_s = dt;
  config.four_channel.force_filter.low_pass.sample_period_s = dt;
  config.virtual_coupling.force_filter.low_pass.sample_period_s = dt;
  config.four_channel.sample_period_s = dt;
  return config;
}

// The device params with the arm mass m_a added to the handle mass (both devices integrate the Cartesian mass).
teleop::SimulatedMasterDeviceParams WithArmMass(teleop::SimulatedMasterDeviceParams device, double arm_mass) {
  struct AddMass {
    double arm_mass;
    void operator()(teleop::HapticDevice3Params& p) const { p.mass += arm_mass; }
    void operator()(teleop::PhantomDeviceParams& p) const { p.cartesian.mass += arm_mass; }
  };
  std::visit(AddMass{arm_mass}, device);
  return device;
}

}  // namespace

std::unique_ptr<teleop::MasterDevice> MakeSessionMasterDevice(const SessionParams& params) {
  const teleop::SimulatedMasterDeviceParams device =
      params.master.lump_arm_mass ? WithArmMass(params.master.device, params.master.human.arm_mass)
                                  : params.master.device;
  std::unique_ptr<teleop::MasterDevice> simulated =
      teleop::MakeSimulatedMasterDevice(device, 1.0 / params.loop_rate_hz, params.intention.Sample(0.0).position);
  if (!params.master.thermal_limit) return simulated;
  return std::make_unique<teleop::ThermallyLimitedMasterDevice>(std::move(simulated), *params.master.thermal_limit,
                                                                1.0 / params.loop_rate_hz);
}

// The models are built once and never change; the device and the controller each carry their own state
// (teleop/master_device.h, teleop/controller.h); everything a tick changes besides is in `State`.
struct MasterSide::Impl {
  struct State {
    teleop::HumanOperatorState human;
    scaling::ScalingMapState scaling{};
    teleop::PassivityState passivity{};
    teleop::TwoPortState two_port{};
    bool wave_taken = false;         // a returning wave has been taken (wave variables)
    std::uint64_t wave_sequence = 0;  // the feedback sequence it came with
    Eigen::Vector3d wave_u = Eigen::Vector3d::Zero();  // the forward wave of the last tick
    Eigen::Vector3d wave_w = Eigen::Vector3d::Zero();  // the returning wave received (or zero) the last tick
    teleop::SlaveFeedback feedback{};
    std::uint64_t sequence = 0;  // of the last tick
    std::uint64_t next_sequence = 0;
    bool feedback_fresh = false;
    Eigen::Vector3d f_human = Eigen::Vector3d::Zero();
    Eigen::Vector3d f_drive = Eigen::Vector3d::Zero();
    Eigen::Vector3d f_A_applied = Eigen::Vector3d::Zero();
    teleop::ControllerOutput controller_output{};
    teleop::PassivityStatus passivity_status = teleop::PassivityStatus::kPassive;
    teleop::MasterDeviceStatus device_status{};
    teleop::FixtureForce fixture_force{};
    teleop::MasterControlState control{};
    Eigen::Vector3d model_force = Eigen::Vector3d::Zero();     // f̂_T_S of the local model (step 4), N
    Eigen::Vector3d model_gradient = Eigen::Vector3d::Zero();  // its G, N/m
    // Safety (docs/safety.md).
    teleop::LinkWatchdogState watchdog{};
    teleop::MasterSafetyState safety{};
    std::size_t next_re_enable = 0;  // index into re_enable_at of the next scripted press
    std::size_t next_emergency_stop = 0;  // index into emergency_stop_at of the next scripted press
    bool re_enable_requested = false;
    bool emergency_stop_requested = false;
    teleop::NotedPeerFrame noted_frame{};
    double commanded_force_N = 0.0;  // |f| of the controller in the last tick, N
    // A live intention (SteerIntention): used in place of the script from the first steered tick on.
    bool steered = false;
    teleop::IntentionSample steered_intention{};
    bool clutch_held_open = false;  // a live clutch key (SetClutchOpen): open in addition to the schedule
  };

  Impl(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> master_device,
       teleop::MasterSideTransport* master_transport, const teleop::SlaveFeedback& initial_feedback);
  bool ClutchEngaged(double t) const noexcept;
  void UpdateSafety(double t) noexcept;
  void ReAnchorToSlave(const Eigen::Vector3d& p_MH) noexcept;
  void Tick() noexcept;

  const double dt;
  const bool lump_arm_mass;
  const bool handle_force_sensor;
  const double arm_mass;
  const std::vector<ClutchInterval> clutch;
  const std::vector<Eigen::Vector3d> recorded_drive;  // replay input, empty = the operator model
  const teleop::IntentionScript intention;
  const teleop::HumanOperator human;
  const scaling::ScalingMap scaling;
  const teleop::ScaledPassivityController passivity;
  const teleop::PassivityMethod passivity_method;
  const teleop::TwoPortPassivityController two_port;
  const teleop::WaveVariableParams wave;
  const teleop::PathGuidanceFixture fixture;
  const teleop::MasterControlLaw control_law;
  const bool local_model;  // force feedback from the slave's local force model (step 4)
  const bool safety_on;
  // Built with the safety on only (their params are validated then).
  std::optional<const teleop::LinkWatchdog> watchdog;
  std::optional<const teleop::MasterSafetyGate> gate;
  const std::vector<double> re_enable_at;
  const std::vector<double> emergency_stop_at;
  const std::uint64_t incarnation;
  Eigen::Vector3d anchor_offset;                                   // o_0, the controller's p_ST_offset
  std::optional<const teleop::VirtualFixtureRenderer> fixture_renderer;  // with the fixture enabled
  std::unique_ptr<teleop::MasterDevice> device;
  std::unique_ptr<teleop::BilateralController> controller;
  teleop::MasterSideTransport* transport;
  State state;
};

MasterSide::Impl::Impl(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> master_device,
                       teleop::MasterSideTransport* master_transport, const teleop::SlaveFeedback& initial_feedback)
    : dt(1.0 / params.loop_rate_hz),
      lump_arm_mass(params.master.lump_arm_mass),
      handle_force_sensor(params.master.handle_force_sensor),
      arm_mass(params.master.human.arm_mass),
      clutch(params.master.clutch),
      recorded_drive(params.master.recorded_operator_drive_force),
      intention(params.intention),
      human(params.master.human, dt),
      scaling(params.scaling),
      passivity(MakeSessionPassivityParams(params)),
      passivity_method(params.passivity_method),
      two_port(MakeSessionTwoPortParams(params)),
      wave(MakeSessionWaveParams(params)),
      fixture(params.master.path_fixture),
      control_law(ControlParams(params)),
      local_model(params.force_feedback == teleop::ForceFeedbackSource::kLocalModel),
      safety_on(params.safety.enabled),
      re_enable_at(params.safety.re_enable_at),
      emergency_stop_at(params.safety.emergency_stop_at),
      incarnation(params.safety.incarnation),
      device(std::move(master_device)),
      transport(master_transport) {
  if (device == nullptr) throw common::ValidationError("session.master.device (null) must be a device");
  const Eigen::Vector3d p0 = params.intention.Sample(0.0).position;
  state.human = human.MakeState(p0);
  state.feedback = initial_feedback;
  state.scaling = scaling.MakeAnchoredState(p0, params.initial_p_ST);
  state.scaling.engaged = ClutchEngaged(0.0);
  anchor_offset = state.scaling.offset_S;
  controller = teleop::MakeBilateralController(PrepareControllerConfig(params, anchor_offset, dt));
  state.controller_output.slave.p_ST_reference = state.scaling.last_p_ST;
  if (params.master.path_fixture_enabled) fixture_renderer.emplace(params.scaling.scale_factors, anchor_offset);
  if (safety_on) {
    watchdog.emplace(MakeSessionWatchdogParams(params));
    gate.emplace(MakeSessionMasterSafetyParams(params));
  }
}

bool MasterSide::Impl::ClutchEngaged(double t) const noexcept {
  for (const ClutchInterval& c : clutch) {
    if (t < c.open_s) return true;
    if (t < c.close_s) return false;
  }
  return true;
}

// Safety, step 1 (master_side.h): the watchdog on what arrived, then the gate.
void MasterSide::Impl::UpdateSafety(double t) noexcept {
  State& s = state;
  teleop::MasterSafetyInput input;
  input.link = watchdog->Update(t, s.feedback_fresh, s.feedback.sequence, s.feedback.incarnation, &s.noted_frame,
                                &s.watchdog);
  input.peer_holding = (s.feedback.status_flags & teleop::kSlaveSafeHold) != 0u;
  input.re_enable = s.re_enable_requested;
  // A press scheduled at τ is pressed by the first tick starting at or after τ (1e-9·T: the ulps of n·T).
  while (s.next_re_enable < re_enable_at.size() && re_enable_at[s.next_re_enable] <= t + 1e-9 * dt) {
    input.re_enable = true;
    ++s.next_re_enable;
  }
  input.emergency_stop = s.emergency_stop_requested;
  while (s.next_emergency_stop < emergency_stop_at.size() &&
         emergency_stop_at[s.next_emergency_stop] <= t + 1e-9 * dt) {
    input.emergency_stop = true;
    ++s.next_emergency_stop;
  }
  input.commanded_force_N = s.commanded_force_N;
  s.re_enable_requested = false;
  s.emergency_stop_requested = false;
  gate->Update(input, &s.safety);
}

// Rejoining (master_side.h "Safety"): the held command and the offset follow the slave's newest position.
void MasterSide::Impl::ReAnchorToSlave(const Eigen::Vector3d& p_MH) noexcept {
  Eigen::Vector3d slave = teleop::AsEigen(state.feedback.p_ST);
  Eigen::Vector3d master = p_MH;
  if (!slave.allFinite() || !master.allFinite()) return;
  scaling.params().slave_workspace.Clamp(&slave);
  scaling.params().master_workspace.Clamp(&master);
  state.scaling.last_p_ST = slave;
  state.scaling.offset_S = slave - scaling.params().scale_factors.slave_meters_per_master_meter.cwiseProduct(master);
}

void MasterSide::Impl::Tick() noexcept {
  State& s = state;
  s.sequence = s.next_sequence++;
  const double t = static_cast<double>(s.sequence) * dt;
  const scaling::ScaleFactors& scales = scaling.params().scale_factors;

  // 1. Newest feedback (latest-value semantics; the previous one is kept otherwise).
  s.feedback_fresh = transport->ReceiveLatestFeedback(&s.feedback);
  if (safety_on) UpdateSafety(t);
  const bool force_enabled = !safety_on || s.safety.mode == teleop::MasterSafetyMode::kEngaged;
  const bool two_port_on = passivity_method == teleop::PassivityMethod::kTwoPort;
  if (two_port_on && s.feedback_fresh) {
    teleop::TakePeerEnergy(s.feedback.sequence, teleop::AsEigen(s.feedback.energy_in_J), &s.two_port);
  }
  // Wave variables: the returning wave of a newer feedback, else zero (a missing wave carries no energy).
  const bool wave_on = passivity_method == teleop::PassivityMethod::kWaveVariables;
  Eigen::Vector3d wave_w = Eigen::Vector3d::Zero();
  if (wave_on && s.feedback_fresh && (!s.wave_taken || s.feedback.sequence > s.wave_sequence) &&
      teleop::AsEigen(s.feedback.wave).allFinite()) {
    wave_w = teleop::AsEigen(s.feedback.wave);
    s.wave_taken = true;
    s.wave_sequence = s.feedback.sequence;
  }

  // 2. Operator.
  const teleop::HapticDevice3State& handle = device->handle();
  const teleop::IntentionSample intention_now = s.steered ? s.steered_intention : intention.Sample(t);
  teleop::HandState hand;
  hand.position = handle.p_MH;
  hand.velocity = handle.v_MH;
  hand.acceleration = handle.a_MH;
  teleop::HumanOperatorOutput hand_force;
  if (recorded_drive.empty()) {
    hand_force = human.Step(intention_now, hand, &s.human);
  } else {
    // Replay: the logged drive force, and F_h from it exactly as HumanOperator::Step forms it.
    const std::size_t n = std::min<std::size_t>(s.sequence, recorded_drive.size() - 1);
    hand_force.force_without_inertia = recorded_drive[n];
    hand_force.f_h_M = lump_arm_mass
                           ? Eigen::Vector3d(hand_force.force_without_inertia - arm_mass * hand.acceleration)
                           : hand_force.force_without_inertia;
  }
  const Eigen::Vector3d f_hand_applied = lump_arm_mass ? hand_force.force_without_inertia : hand_force.f_h_M;
  s.f_human = hand_force.f_h_M;
  s.f_drive = f_hand_applied;

  // 3. Measurement.
  teleop::MasterMeasurement measurement;
  measurement.timestamp_s = t;
  measurement.p_MH = handle.measured_p_MH;
  measurement.v_MH = handle.velocity_estimate;
  measurement.has_handle_force = handle_force_sensor;
  if (handle_force_sensor) measurement.f_H_M = hand_force.f_h_M;

  // 4. Scaling: position command (clutch, workspaces) and force shaping.
  const bool engage = ClutchEngaged(t) && !s.clutch_held_open && force_enabled;
  if (safety_on && s.safety.mode == teleop::MasterSafetyMode::kRejoining) ReAnchorToSlave(measurement.p_MH);
  scaling::PositionCommand position;
  position.p_ST = s.scaling.last_p_ST;
  scaling.MapPosition(measurement.p_MH, measurement.v_MH, engage, &s.scaling, &position);
  const Eigen::Vector3d f_T_S_received = teleop::AsEigen(s.feedback.f_T_S);
  Eigen::Vector3d f_T_S_input = f_T_S_received;
  if (local_model) {
    // The slave's local force model at the slave position commanded now (docs/models.md §10.7).
    const teleop::LocalForceModel model{teleop::AsEigen(s.feedback.model_force_offset),
                                        teleop::AsEigen(s.feedback.model_force_gradient),
                                        teleop::AsEigen(s.feedback.model_anchor)};
    s.model_force = model.Evaluate(position.p_ST);
    s.model_gradient = model.gradient;
    f_T_S_input = s.model_force;
  }
  scaling::ForceCommand shaped;
  shaped.f_H_M = scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S_input);
  scaling.MapForce(f_T_S_input, &shaped);

  // 5. Controller in controller coordinates (offset shift of the clutch), on the shaped force.
  teleop::MasterMeasurement controller_measurement = measurement;
  controller_measurement.p_MH +=
      (s.scaling.offset_S - anchor_offset).cwiseQuotient(scales.slave_meters_per_master_meter);
  teleop::SlaveFeedback controller_feedback = s.feedback;
  controller_feedback.f_T_S = teleop::ToWire(shaped.f_H_M.cwiseQuotient(scales.master_newtons_per_tip_newton));
  s.controller_output = controller->Update(controller_measurement, controller_feedback, dt);
  s.commanded_force_N = s.controller_output.f_A_M.norm();
  s.controller_output.slave.p_ST_reference = position.p_ST;
  s.controller_output.slave.v_ST_reference = position.v_ST;
  if (!s.scaling.engaged) s.controller_output.f_A_M.setZero();
  if (wave_on) {
    // The wave transform renders the force instead of the law's; the clutch open sends and renders nothing.
    s.wave_u.setZero();
    if (s.scaling.engaged) {
      const teleop::MasterWaveOutput rendered =
          teleop::CalcMasterWave(wave, measurement.v_MH, teleop::FilterWave(wave_w, s.wave_w));
      s.controller_output.f_A_M = rendered.f_A_M;
      s.wave_u = rendered.u;
    }
  }

  // 6. Scaled passivity observer / controller on the raw received tip force.
  const teleop::PassivityOutput passive = passivity.Update(s.controller_output.f_A_M, measurement.v_MH,
                                                           f_T_S_received, teleop::AsEigen(s.feedback.v_ST),
                                                           &s.passivity);
  s.passivity_status = passive.status;
  Eigen::Vector3d f_A_command = passive.f_A_M;
  if (two_port_on) {
    const teleop::TwoPortMasterOutput corrected = two_port.UpdateMaster(f_A_command, measurement.v_MH, &s.two_port);
    s.passivity_status = corrected.status;
    f_A_command = corrected.f_A_M;
  }

  // 7. Virtual fixture (at the commanded tip of the current engagement), then the device.
  s.fixture_force = teleop::FixtureForce{};
  if (fixture_renderer && s.scaling.engaged) {
    const Eigen::Vector3d& alpha_p = scales.slave_meters_per_master_meter;
    s.fixture_force = fixture_renderer->RenderAtSlave(
        fixture, alpha_p.cwiseProduct(measurement.p_MH) + s.scaling.offset_S, alpha_p.cwiseProduct(measurement.v_MH));
    f_A_command += s.fixture_force.f_A_M;
  }
  // 8. The device's control mode renders that force (open loop: as it is).
  if (control_law.params().mode != teleop::MasterControlMode::kOpenLoopImpedance) {
    teleop::MasterControlInput control_input;
    control_input.p_MH = measurement.p_MH;
    control_input.v_MH = measurement.v_MH;
    control_input.f_H_M = measurement.f_H_M;
    control_input.has_handle_force = measurement.has_handle_force;
    control_input.f_display_M = f_A_command;
    f_A_command = control_law.Update(control_input, &s.control).f_A_M;
  }
  if (!force_enabled) f_A_command.setZero();
  s.device_status = device->Step(f_hand_applied, f_A_command);
  s.f_A_applied = handle.f_a_M;

  // 9. Command to the slave.
  teleop::MasterCommand command = teleop::MakeMasterCommand(s.sequence, measurement, s.controller_output);
  if (!s.scaling.engaged) command.flags |= teleop::kMasterClutchOpen;
  command.incarnation = incarnation;
  if (safety_on && s.safety.mode == teleop::MasterSafetyMode::kSafeStop) command.flags |= teleop::kMasterSafeStop;
  if (safety_on && s.safety.mode == teleop::MasterSafetyMode::kRejoining) command.flags |= teleop::kMasterRejoin;
  if (two_port_on) command.energy_in_J = teleop::ToWire(s.two_port.input_J);
  if (wave_on) {
    command.wave = teleop::ToWire(s.wave_u);
    s.wave_w = wave_w;
  }
  transport->SendCommand(command);
}

MasterSide::MasterSide(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> device,
                       teleop::MasterSideTransport* transport, const teleop::SlaveFeedback& initial_feedback)
    : impl_(std::make_unique<Impl>(params, std::move(device), transport, initial_feedback)) {}

MasterSide::~MasterSide() = default;

void MasterSide::Tick() noexcept { impl_->Tick(); }
void MasterSide::RequestReEnable() noexcept { impl_->state.re_enable_requested = true; }
void MasterSide::EmergencyStop() noexcept { impl_->state.emergency_stop_requested = true; }
void MasterSide::SteerIntention(const teleop::IntentionSample& intention) noexcept {
  impl_->state.steered = true;
  impl_->state.steered_intention = intention;
}
void MasterSide::SetClutchOpen(bool open) noexcept { impl_->state.clutch_held_open = open; }
void MasterSide::NotePeerFrame(std::uint64_t sequence, std::uint64_t incarnation) noexcept {
  impl_->state.noted_frame = teleop::NotedPeerFrame{true, sequence, incarnation};
}
bool MasterSide::safety_enabled() const noexcept { return impl_->safety_on; }
const teleop::MasterSafetyState& MasterSide::safety_state() const noexcept { return impl_->state.safety; }
const teleop::LinkWatchdogState& MasterSide::watchdog_state() const noexcept { return impl_->state.watchdog; }

std::uint64_t MasterSide::sequence() const noexcept { return impl_->state.sequence; }
const Eigen::Vector3d& MasterSide::p_MH() const noexcept { return impl_->device->handle().p_MH; }
const Eigen::Vector3d& MasterSide::f_A_M() const noexcept { return impl_->state.f_A_applied; }
const Eigen::Vector3d& MasterSide::f_human() const noexcept { return impl_->state.f_human; }
const Eigen::Vector3d& MasterSide::f_operator_drive() const noexcept { return impl_->state.f_drive; }
const teleop::ControllerOutput& MasterSide::controller_output() const noexcept {
  return impl_->state.controller_output;
}
teleop::PassivityStatus MasterSide::passivity_status() const noexcept { return impl_->state.passivity_status; }
const teleop::PassivityState& MasterSide::passivity_state() const noexcept { return impl_->state.passivity; }
const teleop::TwoPortState& MasterSide::two_port_state() const noexcept { return impl_->state.two_port; }
const teleop::MasterDeviceStatus& MasterSide::device_status() const noexcept { return impl_->state.device_status; }
bool MasterSide::clutch_engaged() const noexcept { return impl_->state.scaling.engaged; }
bool MasterSide::feedback_fresh() const noexcept { return impl_->state.feedback_fresh; }
const Eigen::Vector3d& MasterSide::slave_offset() const noexcept { return impl_->state.scaling.offset_S; }
const scaling::ScalingMap& MasterSide::scaling_map() const noexcept { return impl_->scaling; }
const teleop::SlaveFeedback& MasterSide::last_feedback() const noexcept { return impl_->state.feedback; }
double MasterSide::time_step() const noexcept { return impl_->dt; }
const teleop::FixtureForce& MasterSide::fixture_force() const noexcept { return impl_->state.fixture_force; }
const teleop::MasterDevice& MasterSide::device() const noexcept { return *impl_->device; }
const Eigen::Vector3d& MasterSide::local_model_force() const noexcept { return impl_->state.model_force; }
const Eigen::Vector3d& MasterSide::local_model_gradient() const noexcept { return impl_->state.model_gradient; }

}  // namespace nanoteleop::session
