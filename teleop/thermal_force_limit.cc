#include "teleop/thermal_force_limit.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/validation.h"

namespace nanoteleop::teleop {

void ThermalForceLimitParams::ValidateOrThrow() const {
  const common::Validator v("thermal_force_limit");
  v.Positive("peak_force", peak_force, "N");
  v.Positive("continuous_force", continuous_force, "N")
      .Require(continuous_force <= peak_force, "continuous_force", continuous_force, "N",
               "<= peak_force (" + common::FormatQuantity(peak_force, "N") + ")");
  v.Positive("time_constant", time_constant, "s");
  v.InHalfOpenRange("derating_start", derating_start, "", 0.0, 1.0);
}

namespace {
const ThermalForceLimitParams& Validated(const ThermalForceLimitParams& params, double time_step) {
  params.ValidateOrThrow();
  common::Validator("thermal_force_limit").Positive("time_step", time_step, "s");
  return params;
}
}  // namespace

ThermalForceLimit::ThermalForceLimit(const ThermalForceLimitParams& params, double time_step)
    : params_(Validated(params, time_step)),
      decay_(std::exp(-time_step / params.time_constant)),
      one_minus_decay_(-std::expm1(-time_step / params.time_constant)) {}

ThermalForceLimitState ThermalForceLimit::MakeState() const noexcept {
  ThermalForceLimitState state;
  state.force_limit = ForceLimit(0.0);
  return state;
}

double ThermalForceLimit::ForceLimit(double load) const noexcept {
  if (load <= params_.derating_start) return params_.peak_force;
  if (load >= 1.0) return params_.continuous_force;
  const double fraction = (load - params_.derating_start) / (1.0 - params_.derating_start);
  return params_.peak_force - (params_.peak_force - params_.continuous_force) * fraction;
}

Eigen::Vector3d ThermalForceLimit::Limit(const Eigen::Vector3d& f_a_command_M,
                                         ThermalForceLimitState* state) const noexcept {
  // Cool motors: the device's own peak limit (by norm or per axis) is the only one, exactly as without this model.
  if (state->force_limit >= params_.peak_force) return f_a_command_M;
  const double magnitude = f_a_command_M.norm();
  if (!std::isfinite(magnitude) || magnitude <= state->force_limit) return f_a_command_M;
  ++state->derated_ticks;
  return f_a_command_M * (state->force_limit / magnitude);
}

void ThermalForceLimit::Heat(const Eigen::Vector3d& f_a_applied_M, ThermalForceLimitState* state) const noexcept {
  const double magnitude = f_a_applied_M.norm();
  if (!std::isfinite(magnitude)) return;
  const double ratio = magnitude / params_.continuous_force;
  state->load = state->load * decay_ + ratio * ratio * one_minus_decay_;
  state->max_load = std::max(state->max_load, state->load);
  state->force_limit = ForceLimit(state->load);
}

ThermallyLimitedMasterDevice::ThermallyLimitedMasterDevice(std::unique_ptr<MasterDevice> inner,
                                                           const ThermalForceLimitParams& params, double time_step)
    : inner_(std::move(inner)), limit_(params, time_step), state_(limit_.MakeState()) {}

MasterDeviceStatus ThermallyLimitedMasterDevice::Step(const Eigen::Vector3d& f_h_M,
                                                      const Eigen::Vector3d& f_a_command_M) noexcept {
  const unsigned long long derated_before = state_.derated_ticks;
  MasterDeviceStatus status = inner_->Step(f_h_M, limit_.Limit(f_a_command_M, &state_));
  limit_.Heat(inner_->handle().f_a_M, &state_);
  if (state_.derated_ticks != derated_before) status.force_saturated = true;
  return status;
}

}  // namespace nanoteleop::teleop
