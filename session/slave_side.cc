#include "session/slave_side.h"

#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "actuators/cantilever_sensor.h"
#include "actuators/piezo_dynamics.h"
#include "common/validation.h"
#include "scaling/workspace_box.h"

namespace nanoteleop::session {

// The models are built once and never change (the slave model keeps its integrator workspace); everything a tick
// changes is in `State`.
struct SlaveSide::Impl {
  struct State {
    std::array<actuators::SecondOrderState, 2> lateral{};
    actuators::CantileverSensorState sensor;
    teleop::MasterCommand command{};
    simulation::SlaveOutput output{};
    simulation::SlaveStatus status = simulation::SlaveStatus::kOk;
    bool failed = false;
    Eigen::Vector3d reference = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_ST = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_ST = Eigen::Vector3d::Zero();
    Eigen::Vector3d f_measured = Eigen::Vector3d::Zero();
    std::uint32_t flags = 0;
    teleop::SlaveFeedback feedback{};
    std::uint64_t sequence = 0;
    int events_last_tick = 0;
    contact::ParticlePushState particle{};
    contact::ParticlePushStep push{};
  };

  Impl(const SessionParams& params, teleop::SlaveSideTransport* slave_transport);
  Eigen::Vector3d CalcTrueTipForce() const noexcept;
  void ReadSensorAndFill(double time) noexcept;
  void Tick() noexcept;

  const double dt;
  const int substeps;
  const double surface_z;
  const LateralStageModel lateral_model;
  const bool use_sensor;
  const bool sensor_noise;
  const scaling::WorkspaceBox slave_workspace;
  const std::unique_ptr<simulation::SlaveModel> model;
  const actuators::SecondOrderStepper lateral_stepper;
  const actuators::CantileverSensorParams sensor_params;
  const bool particle_enabled;
  const contact::ParticlePushingParams particle_model;
  teleop::SlaveSideTransport* transport;
  State state;
};

SlaveSide::Impl::Impl(const SessionParams& params, teleop::SlaveSideTransport* slave_transport)
    : dt(1.0 / params.loop_rate_hz),
      substeps(params.slave.substeps),
      surface_z(params.slave.surface_z_S),
      lateral_model(params.slave.lateral_stage),
      use_sensor(params.slave.use_force_sensor),
      sensor_noise(params.slave.sensor_noise),
      slave_workspace(params.scaling.slave_workspace),
      model(simulation::MakeSlaveModel(params.slave.model, params.slave.slave, params.slave.dynamic_options)),
      lateral_stepper(params.slave.lateral_dynamics, dt / params.slave.substeps),
      sensor_params(params.slave.sensor),
      particle_enabled(params.slave.particle.enabled),
      particle_model(params.slave.particle.model),
      transport(slave_transport),
      state{.sensor = actuators::MakeCantileverSensorState(MakeSessionStream(params.seed, "sensor"))} {
  const Eigen::Vector3d& p0 = params.initial_p_ST;
  state.status = model->Reset(p0.z() - surface_z, false, &state.output);
  if (state.status != simulation::SlaveStatus::kOk) {
    throw common::ValidationError("session.initial_p_ST.z (" + common::FormatQuantity(p0.z(), "m") +
                                  ") must give a slave equilibrium: " + std::string(model->failure_message()));
  }
  state.lateral[0].position = p0.x();
  state.lateral[1].position = p0.y();
  if (particle_enabled) {
    state.particle.p_PS = params.slave.particle.initial_p_PS;
    state.push = contact::StepParticlePush(particle_model, p0.head<2>(), state.output.state.gap, &state.particle);
  }
  state.reference = p0;
  state.command.p_ST_command = teleop::ToWire(p0);
  state.p_ST = Eigen::Vector3d(p0.x(), p0.y(), surface_z + state.output.state.piezo_position);
  ReadSensorAndFill(0.0);
}

Eigen::Vector3d SlaveSide::Impl::CalcTrueTipForce() const noexcept {
  // Lateral tip force: the particle push reaction, else 0 (flat sample, no friction model).
  if (particle_enabled) {
    return Eigen::Vector3d(state.push.f_T_S.x(), state.push.f_T_S.y(), state.output.state.cantilever_force);
  }
  return Eigen::Vector3d(0.0, 0.0, state.output.state.cantilever_force);
}

void SlaveSide::Impl::ReadSensorAndFill(double time) noexcept {
  const simulation::SlaveState& s = state.output.state;
  constexpr double kLateralForce = 0.0;  // no lateral (friction) force model yet; the channel is kept
  std::uint32_t flags = state.flags;
  if (use_sensor) {
    const actuators::ForceSensorReading reading =
        sensor_noise ? actuators::ReadForceSensor(sensor_params, s.deflection, kLateralForce, state.sensor)
                     : actuators::ReadForceSensorNoiseless(sensor_params, s.deflection, kLateralForce);
    state.f_measured = Eigen::Vector3d(0.0, reading.lateral_force, reading.normal_force);
    if ((reading.flags & (actuators::sensor_flags::kNormalClipped | actuators::sensor_flags::kLateralClipped)) != 0u) {
      flags |= teleop::kSlaveForceSaturated;
    }
  } else {
    state.f_measured = Eigen::Vector3d(0.0, kLateralForce, s.cantilever_force);
  }
  if (particle_enabled) {
    state.f_measured.x() = state.push.f_T_S.x();  // the push reaction is sent ideally (not through the optical lever)
    state.f_measured.y() = state.push.f_T_S.y();
  }
  if (s.in_contact) flags |= teleop::kSlaveInContact;
  if (state.failed) flags |= teleop::kSlaveFault;
  teleop::SlaveFeedback& feedback = state.feedback;
  feedback.sequence = state.sequence;
  feedback.timestamp_s = time;
  feedback.p_ST = teleop::ToWire(state.p_ST);
  feedback.v_ST = teleop::ToWire(state.v_ST);
  feedback.f_T_S = teleop::ToWire(state.f_measured);
  feedback.status_flags = flags;
}

void SlaveSide::Impl::Tick() noexcept {
  const std::uint64_t tick = state.sequence;
  ++state.sequence;
  transport->ReceiveLatestCommand(&state.command);
  const Eigen::Vector3d previous_reference = state.reference;
  Eigen::Vector3d reference = teleop::AsEigen(state.command.p_ST_command);
  state.flags = 0;
  if (!reference.allFinite()) reference = previous_reference;
  if (slave_workspace.Clamp(&reference) != 0) state.flags |= teleop::kSlaveStageSaturated;
  state.reference = reference;
  state.events_last_tick = 0;

  if (!state.failed) {
    const double h = dt / substeps;
    for (int k = 1; k <= substeps; ++k) {
      const double fraction = static_cast<double>(k) / substeps;
      const Eigen::Vector3d r = previous_reference + (reference - previous_reference) * fraction;
      state.status = model->Advance(r.z() - surface_z, h, &state.output);
      state.events_last_tick += state.output.num_events + state.output.num_events_dropped;
      if (state.status != simulation::SlaveStatus::kOk) {
        state.failed = true;
        break;
      }
      for (int axis = 0; axis < 2; ++axis) {
        actuators::SecondOrderState& st = state.lateral[static_cast<std::size_t>(axis)];
        if (lateral_model == LateralStageModel::kIdeal) {
          st.velocity = (r[axis] - st.position) / h;
          st.position = r[axis];
        } else {
          lateral_stepper.Step(r[axis], &st);
        }
      }
      if (particle_enabled) {
        state.push = contact::StepParticlePush(
            particle_model, Eigen::Vector2d(state.lateral[0].position, state.lateral[1].position),
            state.output.state.gap, &state.particle);
      }
    }
  }
  const simulation::SlaveState& s = state.output.state;
  state.p_ST =
      Eigen::Vector3d(state.lateral[0].position, state.lateral[1].position, surface_z + s.piezo_position);
  state.v_ST = Eigen::Vector3d(state.lateral[0].velocity, state.lateral[1].velocity, s.piezo_velocity);
  ReadSensorAndFill(static_cast<double>(tick + 1) * dt);
  transport->SendFeedback(state.feedback);
}

SlaveSide::SlaveSide(const SessionParams& params, teleop::SlaveSideTransport* transport)
    : impl_(std::make_unique<Impl>(params, transport)) {}

SlaveSide::~SlaveSide() = default;

void SlaveSide::Tick() noexcept { impl_->Tick(); }

const teleop::SlaveFeedback& SlaveSide::last_feedback() const noexcept { return impl_->state.feedback; }
const simulation::SlaveState& SlaveSide::state() const noexcept { return impl_->state.output.state; }
const simulation::SlaveOutput& SlaveSide::output() const noexcept { return impl_->state.output; }
const Eigen::Vector3d& SlaveSide::p_ST() const noexcept { return impl_->state.p_ST; }
const Eigen::Vector3d& SlaveSide::reference() const noexcept { return impl_->state.reference; }
Eigen::Vector3d SlaveSide::CalcTrueTipForce() const noexcept { return impl_->CalcTrueTipForce(); }
simulation::SlaveStatus SlaveSide::status() const noexcept { return impl_->state.status; }
int SlaveSide::num_events_last_tick() const noexcept { return impl_->state.events_last_tick; }
std::string_view SlaveSide::failure_message() const noexcept { return impl_->model->failure_message(); }
const simulation::SlaveModel& SlaveSide::model() const noexcept { return *impl_->model; }
double SlaveSide::time_step() const noexcept { return impl_->dt; }
bool SlaveSide::particle_enabled() const noexcept { return impl_->particle_enabled; }
const contact::ParticlePushState& SlaveSide::particle_state() const noexcept { return impl_->state.particle; }
const contact::ParticlePushStep& SlaveSide::last_push() const noexcept { return impl_->state.push; }

}  // namespace nanoteleop::session
