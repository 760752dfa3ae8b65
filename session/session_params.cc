#include "session/session_params.h"

#include <cmath>
#include <string>
#include <utility>

#include "common/validation.h"

namespace nanoteleop::session {

namespace {

constexpr double kMaxLoopRateHz = 10e3;
constexpr int kMaxSubsteps = 1000;
constexpr const char* kAxes[] = {"x", "y", "z"};

}  // namespace

common::RandomGenerator MakeSessionStream(std::uint64_t seed, std::string_view name) noexcept {
  return common::RandomGenerator(seed).Split(common::StreamId(name));
}

teleop::PassivityParams MakeSessionPassivityParams(const SessionParams& params) {
  teleop::PassivityParams p = params.passivity;
  p.scales = params.scaling.scale_factors;
  p.sample_period_s = 1.0 / params.loop_rate_hz;
  p.controller_enabled = params.passivity_method == teleop::PassivityMethod::kOnePort;
  return p;
}

teleop::TwoPortPassivityParams MakeSessionTwoPortParams(const SessionParams& params) {
  teleop::TwoPortPassivityParams p;
  p.scales = params.scaling.scale_factors;
  p.sample_period_s = 1.0 / params.loop_rate_hz;
  p.max_damping = params.passivity.max_damping;
  p.min_velocity = params.passivity.min_velocity;
  return p;
}

teleop::WaveVariableParams MakeSessionWaveParams(const SessionParams& params) {
  teleop::WaveVariableParams p;
  p.scales = params.scaling.scale_factors;
  p.impedance = params.wave_impedance;
  p.period_s = 1.0 / params.loop_rate_hz;
  return p;
}

teleop::LocalForceModelParams MakeSessionLocalModelParams(const SessionParams& params) {
  teleop::LocalForceModelParams p;
  p.update_period_s = 1.0 / params.loop_rate_hz;
  p.time_constant_s = params.local_model.time_constant_s;
  p.min_position_spread_m = params.local_model.min_position_spread_m;
  p.max_gradient = Eigen::Vector3d(0.0, 0.0, params.slave.slave.cantilever.stiffness);
  return p;
}

teleop::LinkWatchdogParams MakeSessionWatchdogParams(const SessionParams& params) {
  return teleop::LinkWatchdogParams{1.0 / params.loop_rate_hz, params.safety.watchdog_periods};
}

teleop::MasterSafetyParams MakeSessionMasterSafetyParams(const SessionParams& params) {
  return teleop::MasterSafetyParams{1.0 / params.loop_rate_hz, params.safety.rejoin_force,
                                    params.safety.rejoin_quiet_time};
}

teleop::SlaveSafetyParams MakeSessionSlaveSafetyParams(const SessionParams& params) {
  return teleop::SlaveSafetyParams{1.0 / params.loop_rate_hz, params.safety.retract_distance,
                                   params.safety.retract_speed};
}

int LocalModelPublishDivider(const SessionParams& params) noexcept {
  if (params.local_model.rate_hz <= 0.0) return 1;
  return static_cast<int>(std::lround(params.loop_rate_hz / params.local_model.rate_hz));
}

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
  teleop::ValidateOrThrow(master.device);
  master.human.ValidateOrThrow();
  if (master.thermal_limit) master.thermal_limit->ValidateOrThrow();
  {
    teleop::MasterControlParams control = master.control;
    control.sample_period_s = 1.0 / loop_rate_hz;
    control.ValidateOrThrow();
    v.Require(control.mode == teleop::MasterControlMode::kOpenLoopImpedance || master.handle_force_sensor,
              "master.handle_force_sensor", 0.0, "",
              "on for master.control.mode = " + std::string(teleop::MasterControlModeName(control.mode)) +
                  " (a closed-loop mode reads the hand force)");
  }
  scaling.ValidateOrThrow();
  for (int i = 0; i < 3; ++i) {
    const std::string field = std::string("initial_p_ST.") + kAxes[i];
    v.InClosedRange(field, initial_p_ST[i], "m", scaling.slave_workspace.lower[i], scaling.slave_workspace.upper[i]);
  }
  v.NonNegative("passivity_tolerance_J", passivity_tolerance_J, "J");
  MakeSessionPassivityParams(*this).ValidateOrThrow();
  v.Positive("wave_impedance", wave_impedance, "N·s/m");
  MakeSessionWaveParams(*this).ValidateOrThrow();
  if (passivity_method == teleop::PassivityMethod::kWaveVariables &&
      controller.kind != teleop::ControllerKind::kForceReflecting) {
    throw common::ValidationError("session.passivity_method (wave_variables) needs controller.kind = force_reflecting "
                                  "(position forward, force back), not " +
                                  std::string(teleop::ControllerKindName(controller.kind)));
  }
  link.ValidateOrThrow("link");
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
  {
    v.Positive("slave.force_control.damping", slave.force_control.damping, "N·s/m");
    v.Positive("slave.force_control.bandwidth_hz", slave.force_control.bandwidth_hz, "Hz");
    v.Positive("slave.force_control.max_force", slave.force_control.max_force, "N");
    v.NonNegative("slave.force_control.observer_bandwidth_hz", slave.force_control.observer_bandwidth_hz, "Hz");
    for (int i = 0; i < 3; ++i) {
      v.Positive(std::string("slave.force_control.servo_stiffness.") + kAxes[i], slave.force_control.servo_stiffness[i],
                 "N/m");
      v.NonNegative(std::string("slave.force_control.servo_damping.") + kAxes[i], slave.force_control.servo_damping[i],
                    "N·s/m");
    }
  }
  if (force_feedback == teleop::ForceFeedbackSource::kLocalModel) {
    if (local_model.rate_hz != 0.0) {
      v.Require(local_model.rate_hz > 0.0 && local_model.rate_hz <= loop_rate_hz, "local_model.rate_hz",
                local_model.rate_hz, "Hz", "0 (the loop rate) or in (0, loop_rate_hz]");
      const double divider = loop_rate_hz / local_model.rate_hz;
      v.Require(std::abs(divider - std::round(divider)) <= 1e-9 * divider, "local_model.rate_hz", local_model.rate_hz,
                "Hz", "a divisor of loop_rate_hz (loop_rate_hz/rate_hz an integer)");
    }
    MakeSessionLocalModelParams(*this).ValidateOrThrow();
  }
  if (master.path_fixture_enabled) master.path_fixture.ValidateOrThrow();
  if (slave.use_force_sensor) slave.sensor.ValidateOrThrow();
  if (safety.enabled) {
    v.Require(safety.watchdog_periods >= 1, "safety.watchdog_periods", safety.watchdog_periods, "", ">= 1");
    v.Positive("safety.retract_distance", safety.retract_distance, "m");
    v.Positive("safety.retract_speed", safety.retract_speed, "m/s");
    v.Positive("safety.rejoin_force", safety.rejoin_force, "N");
    v.NonNegative("safety.rejoin_quiet_time", safety.rejoin_quiet_time, "s");
    for (const auto& [field, times] : {std::pair{"safety.re_enable_at", &safety.re_enable_at},
                                       std::pair{"safety.emergency_stop_at", &safety.emergency_stop_at}}) {
      double previous = 0.0;
      for (std::size_t i = 0; i < times->size(); ++i) {
        const std::string name = std::string(field) + "[" + std::to_string(i) + "]";
        const double time = (*times)[i];
        v.Finite(name, time, "s");
        v.Require(time >= previous && (i == 0 || time > previous), name, time, "s",
                  i == 0 ? ">= 0" : "> the time before it (ascending)");
        previous = time;
      }
    }
  }
  // The controller parameters are validated by MakeBilateralController (with the session's scales and periods).
}

}  // namespace nanoteleop::session
