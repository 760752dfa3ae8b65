#include "session/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "common/validation.h"

namespace nanoteleop::session {

namespace {

constexpr double kMaxLoopRateHz = 10e3;
constexpr int kMaxSubsteps = 1000;

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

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

teleop::PassivityParams PreparePassivityParams(const SessionParams& params, double dt) {
  teleop::PassivityParams p = params.passivity;
  p.scales = params.scaling.scale_factors;
  p.sample_period_s = dt;
  p.controller_enabled = params.passivity_controller;
  return p;
}

teleop::HapticDevice3Params DeviceParams(const SessionParams& params) {
  teleop::HapticDevice3Params p = params.master.device;
  if (params.master.lump_arm_mass) p.mass += params.master.human.arm_mass;
  return p;
}

teleop::PhantomDeviceParams PhantomParams(const SessionParams& params) {
  teleop::PhantomDeviceParams p = params.master.phantom;
  if (params.master.lump_arm_mass) p.cartesian.mass += params.master.human.arm_mass;
  return p;
}

double SessionDuration(const SessionParams& params) {
  return params.duration_s > 0.0 ? params.duration_s : params.intention.duration();
}

}  // namespace

common::RandomGenerator MakeSessionStream(std::uint64_t seed, std::string_view name) noexcept {
  return common::RandomGenerator(seed).Split(common::StreamId(name));
}

// --- validation ------------------------------------------------------------------------------------------------

void SessionParams::ValidateOrThrow() const {
  const common::Validator v("session");
  v.Require(loop_rate_hz > 0.0 && loop_rate_hz <= kMaxLoopRateHz, "loop_rate_hz", loop_rate_hz, "Hz",
            "in (0, 10 kHz]");
  v.NonNegative("duration_s", duration_s, "s");
  if (duration_s == 0.0) {
    v.Require(intention.duration() > 0.0, "intention.duration", intention.duration(), "s",
              "> 0 when duration_s is 0");
  }
  double previous_close = -1e300;
  for (std::size_t i = 0; i < master.recorded_operator_drive_force.size(); ++i) {
    if (master.recorded_operator_drive_force[i].allFinite()) continue;
    for (int axis = 0; axis < 3; ++axis) {
      static constexpr const char* kAxisNames[] = {".x", ".y", ".z"};
      v.Finite("master.recorded_operator_drive_force[" + std::to_string(i) + "]" + kAxisNames[axis],
               master.recorded_operator_drive_force[i][axis], "N");
    }
  }
  for (std::size_t i = 0; i < master.clutch.size(); ++i) {
    const ClutchInterval& c = master.clutch[i];
    const std::string name = "master.clutch[" + std::to_string(i) + "]";
    v.Finite(name + ".open_s", c.open_s, "s");
    v.GreaterThan(name + ".close_s", c.close_s, "s", c.open_s, "> open_s");
    v.Require(c.open_s >= previous_close, name + ".open_s", c.open_s, "s",
              ">= the previous interval's close_s (sorted, non-overlapping)");
    previous_close = c.close_s;
  }
  if (master.device_kind == MasterDeviceKind::kCartesian) {
    master.device.ValidateOrThrow();
  } else {
    master.phantom.ValidateOrThrow();
  }
  master.human.ValidateOrThrow();
  scaling.ValidateOrThrow();
  for (int i = 0; i < 3; ++i) {
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    const std::string field = std::string("initial_p_ST.") + kAxes[i];
    v.InClosedRange(field, initial_p_ST[i], "m", scaling.slave_workspace.lower[i], scaling.slave_workspace.upper[i]);
  }
  v.NonNegative("passivity_tolerance_J", passivity_tolerance_J, "J");
  PreparePassivityParams(*this, 1.0 / loop_rate_hz).ValidateOrThrow();
  link.command.ValidateOrThrow();
  link.feedback.ValidateOrThrow();
  v.Require(slave.substeps >= 1 && slave.substeps <= kMaxSubsteps, "slave.substeps", slave.substeps, "",
            "in [1, 1000]");
  v.Finite("slave.surface_z_S", slave.surface_z_S, "m");
  slave.slave.ValidateOrThrow();
  slave.lateral_dynamics.ValidateOrThrow();
  if (slave.particle.enabled) {
    slave.particle.model.ValidateOrThrow();
    v.Finite("slave.particle.initial_p_PS.x", slave.particle.initial_p_PS.x(), "m");
    v.Finite("slave.particle.initial_p_PS.y", slave.particle.initial_p_PS.y(), "m");
  }
  if (master.path_fixture_enabled) master.path_fixture.ValidateOrThrow();
  if (slave.use_force_sensor) slave.sensor.ValidateOrThrow();
  // The controller parameters are validated by MakeBilateralController (with the session's scales and periods).
}

// --- ring buffer -------------------------------------------------------------------------------------------------

SampleRingBuffer::SampleRingBuffer(std::size_t capacity) : buffer_(std::max<std::size_t>(capacity, 1)) {}

void SampleRingBuffer::Push(const SessionSample& sample) noexcept {
  buffer_[next_] = sample;
  next_ = next_ + 1 == buffer_.size() ? 0 : next_ + 1;
  size_ = std::min(size_ + 1, buffer_.size());
  ++total_;
}

const SessionSample& SampleRingBuffer::operator[](std::size_t i) const noexcept {
  const std::size_t oldest = size_ < buffer_.size() ? 0 : next_;
  return buffer_[(oldest + i) % buffer_.size()];
}

// --- master side -------------------------------------------------------------------------------------------------

MasterSide::MasterSide(const SessionParams& params, teleop::MasterSideTransport* transport,
                       const teleop::SlaveFeedback& initial_feedback)
    : dt_(1.0 / params.loop_rate_hz),
      device_kind_(params.master.device_kind),
      lump_arm_mass_(params.master.lump_arm_mass),
      handle_force_sensor_(params.master.handle_force_sensor),
      clutch_(params.master.clutch),
      intention_(params.intention),
      human_(params.master.human, dt_),
      human_state_(human_.MakeState(params.intention.Sample(0.0).position)),
      scaling_(params.scaling),
      passivity_(PreparePassivityParams(params, dt_)),
      transport_(transport),
      feedback_(initial_feedback),
      recorded_drive_(params.master.recorded_operator_drive_force),
      arm_mass_(params.master.human.arm_mass) {
  const Eigen::Vector3d p0 = params.intention.Sample(0.0).position;
  if (device_kind_ == MasterDeviceKind::kCartesian) {
    device_ = std::make_unique<teleop::HapticDevice3>(DeviceParams(params), dt_);
    device_state_ = device_->MakeState(p0);
  } else {
    phantom_ = std::make_unique<teleop::PhantomDevice>(PhantomParams(params), dt_);
    phantom_state_ = phantom_->MakeState(p0);
  }
  scaling_state_ = scaling_.MakeAnchoredState(p0, params.initial_p_ST);
  scaling_state_.engaged = ClutchEngaged(0.0);
  anchor_offset_ = scaling_state_.offset_S;
  controller_ = teleop::MakeBilateralController(PrepareControllerConfig(params, anchor_offset_, dt_));
  controller_output_.slave.p_ST_reference = scaling_state_.last_p_ST;
  fixture_enabled_ = params.master.path_fixture_enabled;
  if (fixture_enabled_) {
    fixture_ = params.master.path_fixture;
    fixture_renderer_ =
        std::make_unique<teleop::VirtualFixtureRenderer>(params.scaling.scale_factors, anchor_offset_);
  }
}

const Eigen::Vector3d& MasterSide::p_MH() const noexcept {
  return device_kind_ == MasterDeviceKind::kCartesian ? device_state_.p_MH : phantom_state_.cartesian.p_MH;
}

bool MasterSide::ClutchEngaged(double t) const noexcept {
  for (const ClutchInterval& c : clutch_) {
    if (t < c.open_s) return true;
    if (t < c.close_s) return false;
  }
  return true;
}

void MasterSide::Tick() noexcept {
  sequence_ = next_sequence_++;
  const double t = static_cast<double>(sequence_) * dt_;
  const scaling::ScaleFactors& scales = scaling_.params().scale_factors;

  // 1. Newest feedback (latest-value semantics; the previous one is kept otherwise).
  feedback_fresh_ = transport_->ReceiveLatestFeedback(&feedback_);

  // 2. Operator.
  teleop::HapticDevice3State& dev = device_kind_ == MasterDeviceKind::kCartesian ? device_state_
                                                                                  : phantom_state_.cartesian;
  const teleop::IntentionSample intention = intention_.Sample(t);
  teleop::HandState hand;
  hand.position = dev.p_MH;
  hand.velocity = dev.v_MH;
  hand.acceleration = dev.a_MH;
  teleop::HumanOperatorOutput human;
  if (recorded_drive_.empty()) {
    human = human_.Step(intention, hand, &human_state_);
  } else {
    // Replay: the logged drive force, and F_h from it exactly as HumanOperator::Step forms it.
    const std::size_t n = std::min<std::size_t>(sequence_, recorded_drive_.size() - 1);
    human.force_without_inertia = recorded_drive_[n];
    human.f_h_M = lump_arm_mass_ ? Eigen::Vector3d(human.force_without_inertia - arm_mass_ * hand.acceleration)
                                 : human.force_without_inertia;
  }
  const Eigen::Vector3d f_hand_applied = lump_arm_mass_ ? human.force_without_inertia : human.f_h_M;
  f_human_ = human.f_h_M;
  f_drive_ = f_hand_applied;

  // 3. Measurement.
  teleop::MasterMeasurement measurement;
  measurement.timestamp_s = t;
  measurement.p_MH = dev.measured_p_MH;
  measurement.v_MH = dev.velocity_estimate;
  measurement.has_handle_force = handle_force_sensor_;
  if (handle_force_sensor_) measurement.f_H_M = human.f_h_M;

  // 4. Scaling: position command (clutch, workspaces) and force shaping.
  const bool engage = ClutchEngaged(t);
  scaling::PositionCommand position;
  position.p_ST = scaling_state_.last_p_ST;
  scaling_.MapPosition(measurement.p_MH, measurement.v_MH, engage, &scaling_state_, &position);
  const Eigen::Vector3d f_T_S_received = teleop::AsEigen(feedback_.f_T_S);
  scaling::ForceCommand shaped;
  shaped.f_H_M = scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S_received);
  scaling_.MapForce(f_T_S_received, &shaped);

  // 5. Controller in controller coordinates (offset shift of the clutch), on the shaped force.
  teleop::MasterMeasurement controller_measurement = measurement;
  controller_measurement.p_MH +=
      (scaling_state_.offset_S - anchor_offset_).cwiseQuotient(scales.slave_meters_per_master_meter);
  teleop::SlaveFeedback controller_feedback = feedback_;
  controller_feedback.f_T_S = teleop::ToWire(shaped.f_H_M.cwiseQuotient(scales.master_newtons_per_tip_newton));
  controller_output_ = controller_->Update(controller_measurement, controller_feedback, dt_);
  controller_output_.slave.p_ST_reference = position.p_ST;
  controller_output_.slave.v_ST_reference = position.v_ST;
  if (!scaling_state_.engaged) controller_output_.f_A_M.setZero();

  // 6. Scaled passivity observer / controller on the raw received tip force.
  const teleop::PassivityOutput passive = passivity_.Update(controller_output_.f_A_M, measurement.v_MH,
                                                            f_T_S_received, teleop::AsEigen(feedback_.v_ST),
                                                            &passivity_state_);
  passivity_status_ = passive.status;

  // 7. Virtual fixture (at the commanded tip of the current engagement), then the device.
  Eigen::Vector3d f_A_command = passive.f_A_M;
  fixture_force_ = teleop::FixtureForce{};
  if (fixture_enabled_ && scaling_state_.engaged) {
    const Eigen::Vector3d& alpha_p = scales.slave_meters_per_master_meter;
    fixture_force_ = fixture_renderer_->RenderAtSlave(fixture_, alpha_p.cwiseProduct(measurement.p_MH) +
                                                                    scaling_state_.offset_S,
                                                      alpha_p.cwiseProduct(measurement.v_MH));
    f_A_command += fixture_force_.f_A_M;
  }
  if (device_kind_ == MasterDeviceKind::kCartesian) {
    device_status_ = static_cast<std::int32_t>(device_->Step(f_hand_applied, f_A_command, &device_state_));
  } else {
    device_status_ = static_cast<std::int32_t>(phantom_->Step(f_hand_applied, f_A_command, &phantom_state_));
  }
  f_A_applied_ = dev.f_a_M;

  // 8. Command to the slave.
  teleop::MasterCommand command = teleop::MakeMasterCommand(sequence_, measurement, controller_output_);
  if (!scaling_state_.engaged) command.flags |= teleop::kMasterClutchOpen;
  transport_->SendCommand(command);
}

// --- slave side --------------------------------------------------------------------------------------------------

SlaveSide::SlaveSide(const SessionParams& params, teleop::SlaveSideTransport* transport)
    : dt_(1.0 / params.loop_rate_hz),
      substeps_(params.slave.substeps),
      surface_z_(params.slave.surface_z_S),
      lateral_model_(params.slave.lateral_stage),
      use_sensor_(params.slave.use_force_sensor),
      sensor_noise_(params.slave.sensor_noise),
      slave_workspace_(params.scaling.slave_workspace),
      model_(simulation::MakeSlaveModel(params.slave.model, params.slave.slave, params.slave.dynamic_options)),
      lateral_stepper_(params.slave.lateral_dynamics, dt_ / params.slave.substeps),
      sensor_params_(params.slave.sensor),
      sensor_state_(actuators::MakeCantileverSensorState(MakeSessionStream(params.seed, "sensor"))),
      transport_(transport) {
  const Eigen::Vector3d& p0 = params.initial_p_ST;
  status_ = model_->Reset(p0.z() - surface_z_, false, &output_);
  if (status_ != simulation::SlaveStatus::kOk) {
    throw common::ValidationError("session.initial_p_ST.z (" + common::FormatQuantity(p0.z(), "m") +
                                  ") must give a slave equilibrium: " + std::string(model_->failure_message()));
  }
  lateral_state_[0].position = p0.x();
  lateral_state_[1].position = p0.y();
  particle_enabled_ = params.slave.particle.enabled;
  if (particle_enabled_) {
    particle_model_ = params.slave.particle.model;
    particle_state_.p_PS = params.slave.particle.initial_p_PS;
    push_step_ = contact::StepParticlePush(particle_model_, p0.head<2>(), output_.state.gap, &particle_state_);
  }
  reference_ = p0;
  command_.p_ST_command = teleop::ToWire(p0);
  p_ST_ = Eigen::Vector3d(p0.x(), p0.y(), surface_z_ + output_.state.piezo_position);
  ReadSensorAndFill(0.0);
}

Eigen::Vector3d SlaveSide::CalcTrueTipForce() const noexcept {
  // Lateral tip force: the particle push reaction, else 0 (flat sample, no friction model).
  if (particle_enabled_) {
    return Eigen::Vector3d(push_step_.f_T_S.x(), push_step_.f_T_S.y(), output_.state.cantilever_force);
  }
  return Eigen::Vector3d(0.0, 0.0, output_.state.cantilever_force);
}

std::string_view SlaveSide::failure_message() const noexcept { return model_->failure_message(); }

void SlaveSide::ReadSensorAndFill(double time) noexcept {
  const simulation::SlaveState& s = output_.state;
  constexpr double kLateralForce = 0.0;  // no lateral (friction) force model yet; the channel is kept
  std::uint32_t flags = flags_;
  if (use_sensor_) {
    const actuators::ForceSensorReading reading =
        sensor_noise_ ? actuators::ReadForceSensor(sensor_params_, s.deflection, kLateralForce, sensor_state_)
                      : actuators::ReadForceSensorNoiseless(sensor_params_, s.deflection, kLateralForce);
    f_measured_ = Eigen::Vector3d(0.0, reading.lateral_force, reading.normal_force);
    if ((reading.flags & (actuators::sensor_flags::kNormalClipped | actuators::sensor_flags::kLateralClipped)) != 0u) {
      flags |= teleop::kSlaveForceSaturated;
    }
  } else {
    f_measured_ = Eigen::Vector3d(0.0, kLateralForce, s.cantilever_force);
  }
  if (particle_enabled_) {
    f_measured_.x() = push_step_.f_T_S.x();  // the push reaction is sent ideally (not through the optical lever)
    f_measured_.y() = push_step_.f_T_S.y();
  }
  if (s.in_contact) flags |= teleop::kSlaveInContact;
  if (failed_) flags |= teleop::kSlaveFault;
  feedback_.sequence = sequence_;
  feedback_.timestamp_s = time;
  feedback_.p_ST = teleop::ToWire(p_ST_);
  feedback_.v_ST = teleop::ToWire(v_ST_);
  feedback_.f_T_S = teleop::ToWire(f_measured_);
  feedback_.status_flags = flags;
}

void SlaveSide::Tick() noexcept {
  const std::uint64_t tick = sequence_;
  ++sequence_;
  transport_->ReceiveLatestCommand(&command_);
  const Eigen::Vector3d previous_reference = reference_;
  Eigen::Vector3d reference = teleop::AsEigen(command_.p_ST_command);
  flags_ = 0;
  if (!reference.allFinite()) reference = previous_reference;
  if (slave_workspace_.Clamp(&reference) != 0) flags_ |= teleop::kSlaveStageSaturated;
  reference_ = reference;
  events_last_tick_ = 0;

  if (!failed_) {
    const double h = dt_ / substeps_;
    for (int k = 1; k <= substeps_; ++k) {
      const double fraction = static_cast<double>(k) / substeps_;
      const Eigen::Vector3d r = previous_reference + (reference - previous_reference) * fraction;
      status_ = model_->Advance(r.z() - surface_z_, h, &output_);
      events_last_tick_ += output_.num_events + output_.num_events_dropped;
      if (status_ != simulation::SlaveStatus::kOk) {
        failed_ = true;
        break;
      }
      for (int axis = 0; axis < 2; ++axis) {
        actuators::SecondOrderState& st = lateral_state_[static_cast<std::size_t>(axis)];
        if (lateral_model_ == LateralStageModel::kIdeal) {
          st.velocity = (r[axis] - st.position) / h;
          st.position = r[axis];
        } else {
          lateral_stepper_.Step(r[axis], &st);
        }
      }
      if (particle_enabled_) {
        push_step_ = contact::StepParticlePush(
            particle_model_, Eigen::Vector2d(lateral_state_[0].position, lateral_state_[1].position),
            output_.state.gap, &particle_state_);
      }
    }
  }
  const simulation::SlaveState& s = output_.state;
  p_ST_ = Eigen::Vector3d(lateral_state_[0].position, lateral_state_[1].position, surface_z_ + s.piezo_position);
  v_ST_ = Eigen::Vector3d(lateral_state_[0].velocity, lateral_state_[1].velocity, s.piezo_velocity);
  ReadSensorAndFill(static_cast<double>(tick + 1) * dt_);
  transport_->SendFeedback(feedback_);
}

// --- session -----------------------------------------------------------------------------------------------------

Session::Session(const SessionParams& params, SampleRingBuffer* ring, SampleCallback callback)
    : params_((params.ValidateOrThrow(), params)), ring_(ring), callback_(std::move(callback)) {
  teleop::InProcessLinkParams link = params_.link;
  link.command.seed = MakeSessionStream(params_.seed, "transport.command").key();
  link.feedback.seed = MakeSessionStream(params_.seed, "transport.feedback").key();
  link_ = std::make_unique<teleop::InProcessLink>(link);
  slave_ = std::make_unique<SlaveSide>(params_, &link_->slave_side());
  master_ = std::make_unique<MasterSide>(params_, &link_->master_side(), slave_->last_feedback());
  total_ticks_ = static_cast<std::uint64_t>(std::ceil(SessionDuration(params_) * params_.loop_rate_hz - 1e-6));
  if (!params_.master.recorded_operator_drive_force.empty()) {
    total_ticks_ = std::min<std::uint64_t>(total_ticks_, params_.master.recorded_operator_drive_force.size());
  }
  previous_cantilever_force_ = slave_->state().cantilever_force;
}

const SessionSample& Session::Step() noexcept {
  const auto start = std::chrono::steady_clock::now();
  master_->Tick();
  slave_->Tick();

  SessionSample& s = sample_;
  const simulation::SlaveState& state = slave_->state();
  s.sequence = master_->sequence();
  s.time_s = static_cast<double>(master_->sequence() + 1) * master_->time_step();
  s.p_MH = ToArray(master_->p_MH());
  s.f_H_M = ToArray(master_->f_A_M());
  s.f_human = ToArray(master_->f_human());
  s.f_operator_drive = ToArray(master_->f_operator_drive());
  s.p_ST = ToArray(slave_->p_ST());
  s.p_ST_reference = ToArray(slave_->reference());
  s.f_T_S = ToArray(slave_->CalcTrueTipForce());
  s.f_T_S_measured = slave_->last_feedback().f_T_S;
  s.gap_m = state.gap;
  s.deflection_m = state.deflection;
  s.in_contact = state.in_contact;
  s.neck_formed = state.neck_formed;
  s.clutch_engaged = master_->clutch_engaged();
  s.feedback_fresh = master_->feedback_fresh();
  s.energy_observed_J = ToArray(master_->passivity_state().energy_J);
  s.controller_status = static_cast<std::int32_t>(master_->controller_output().status);
  s.passivity_status = static_cast<std::int32_t>(master_->passivity_status());
  s.device_status = master_->device_status();
  s.slave_status = static_cast<std::int32_t>(slave_->status());
  s.slave_flags = slave_->last_feedback().status_flags;
  s.num_slave_events = slave_->num_events_last_tick();
  s.p_PS = {slave_->particle_state().p_PS.x(), slave_->particle_state().p_PS.y()};
  s.push_force_N = slave_->last_push().push_force;
  s.pushing_mode = static_cast<std::int32_t>(slave_->last_push().mode);
  s.f_fixture_M = ToArray(master_->fixture_force().f_A_M);
  s.fixture_deviation_m = master_->fixture_force().deviation_m;

  UpdateSummary();
  summary_.wall_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (ring_ != nullptr) ring_->Push(s);
  if (callback_) callback_(s);
  return s;
}

std::uint64_t Session::Run(std::uint64_t max_ticks) noexcept {
  std::uint64_t n = 0;
  while (!finished() && (max_ticks == 0 || n < max_ticks)) {
    Step();
    ++n;
  }
  return n;
}

void Session::UpdateSummary() noexcept {
  SessionSummary& m = summary_;
  const SessionSample& s = sample_;
  const scaling::ScaleFactors& scales = params_.scaling.scale_factors;
  const Eigen::Vector3d f_A = master_->f_A_M();
  const Eigen::Vector3d f_T = slave_->CalcTrueTipForce();
  const double cantilever_force = f_T.z();
  const std::uint64_t n = m.num_ticks;
  ++m.num_ticks;
  m.simulated_time_s = s.time_s;

  if (master_->clutch_engaged()) {
    force_error_sq_sum_ += (scales.master_newtons_per_tip_newton.cwiseProduct(f_T) - f_A).squaredNorm();
    const Eigen::Vector3d error = slave_->p_ST() - (scales.slave_meters_per_master_meter.cwiseProduct(master_->p_MH()) +
                                                    master_->slave_offset());
    position_error_sq_sum_ += error.squaredNorm();
    position_error_sq_axis_ += error.cwiseAbs2();
    ++position_error_count_;
    m.position_tracking_max_m = std::max(m.position_tracking_max_m, error.norm());
  }
  m.max_master_force_N = std::max(m.max_master_force_N, f_A.norm());

  // Jump-in: the first tick in which the slave is in contact or has formed a neck.
  if (!contact_seen_ && (s.in_contact || s.neck_formed)) {
    contact_seen_ = true;
    m.jump_in_detected = true;
    m.jump_in_time_s = s.time_s;
    m.slave_jump_in_force_N = cantilever_force - previous_cantilever_force_;
    jump_tick_ = n;
    pre_jump_master_force_ = f_A.z();  // this tick's master force was computed before the jump was known
    jump_window_ = static_cast<std::uint64_t>(params_.link.feedback.delay_ticks + params_.link.command.delay_ticks) + 3;
  } else if (contact_seen_) {
    if (n <= jump_tick_ + jump_window_) {
      const double change = f_A.z() - pre_jump_master_force_;
      if (change < m.felt_jump_in_force_N) {
        m.felt_jump_in_force_N = change;
        m.felt_jump_in_ticks = static_cast<int>(n - jump_tick_);
      }
    }
    m.slave_pull_off_force_N = std::max(m.slave_pull_off_force_N, -cantilever_force);
    m.felt_pull_off_force_N = std::max(m.felt_pull_off_force_N, -f_A.z());
  }
  previous_cantilever_force_ = cantilever_force;

  const teleop::PassivityState& ps = master_->passivity_state();
  m.min_energy_observed_J = std::min(m.min_energy_observed_J, ps.energy_J.minCoeff());
  m.dissipated_energy_J = ps.dissipated_J.sum();
  m.passive = m.min_energy_observed_J >= -params_.passivity_tolerance_J;
  if (!master_->feedback_fresh()) ++m.stale_feedback_ticks;
  if (master_->controller_output().status == teleop::ControllerStatus::kSaturated) ++m.controller_saturated_ticks;
  if (master_->device_status() == 1) ++m.device_saturated_ticks;  // kForceSaturated / kTorqueSaturated
  if (slave_->status() != simulation::SlaveStatus::kOk) ++m.slave_failures;
}

SessionSummary Session::summary() const noexcept {
  SessionSummary m = summary_;
  if (position_error_count_ > 0) {
    const double count = static_cast<double>(position_error_count_);
    m.force_tracking_rms_N = std::sqrt(force_error_sq_sum_ / count);
    m.position_tracking_rms_m = std::sqrt(position_error_sq_sum_ / count);
    m.position_tracking_rms_axis_m = (position_error_sq_axis_ / count).cwiseSqrt();
  }
  m.commands_lost = link_->command_channel().lost();
  m.feedback_lost = link_->feedback_channel().lost();
  m.real_time_factor = m.wall_time_s > 0.0 ? m.simulated_time_s / m.wall_time_s : 0.0;
  return m;
}

}  // namespace nanoteleop::session
