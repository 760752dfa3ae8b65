#pragma once
/// Thermal force limit of a haptic master: the device renders its peak force for short periods and only its
/// continuous force for long ones, because the motor windings heat with the square of the current (∝ force).
/// Devices report both ratings (OpenHaptics HD_NOMINAL_MAX_FORCE / HD_NOMINAL_MAX_CONTINUOUS_FORCE; docs/models.md
/// §9.2: ~3.3 N peak, ~0.9 N continuous), and their drivers lower the force clamp as the motors warm.
///
/// Model (docs/models.md §9.2 "Warm-motor force limit"; I²t protection with a first-order winding):
///   normalised winding load θ:   τ_th·θ̇ = (|F_a|/F_cont)² − θ,   θ(0) = 0,
///   updated exactly per tick with the applied force held:  θ⁺ = θ·e^(−T/τ_th) + (|F_a|/F_cont)²·(1 − e^(−T/τ_th)).
///   A force held at F_cont settles at θ = 1 (the rating), so θ is "fraction of the continuous rating reached".
///   Force clamp (the warm-motor ramp of vendor drivers, which start lowering the clamp at 70 % of the limit):
///     F_lim(θ) = F_peak                                             for θ ≤ θ_on = 0.7,
///              = F_peak − (F_peak − F_cont)·(θ − θ_on)/(1 − θ_on)   for θ_on < θ < 1,
///              = F_cont                                             for θ ≥ 1,
///   and the actuator command is scaled to |F_a| ≤ F_lim (direction kept) before the device applies it (the device
///   then applies its own peak limit as before). So a run can never hold more than F_cont for longer than about
///   τ_th·ln(1/(1 − F_cont²/F²)) past the ramp, and θ stays bounded by max(1, θ reached below the ramp).
/// Units: forces N, τ_th s, T s, θ dimensionless. Frame: F_a in the master base frame M.
/// Validity: one thermal time constant for all motors (the per-joint split of a Phantom is not modelled); the load
/// uses the applied Cartesian force norm, not joint torques. τ_th is a property of the device; tens of seconds is
/// typical of the small DC motors of desktop devices (a default, not a published value).
/// Models constant, state outside: `ThermalForceLimit` is const; `ThermalForceLimitState` is the caller's.

#include <memory>

#include <Eigen/Core>

#include "teleop/master_device.h"

namespace nanoteleop::teleop {

struct ThermalForceLimitParams {
  double peak_force = 3.0;         ///< F_peak, N (> 0): the clamp while the motors are cool
  double continuous_force = 0.9;   ///< F_cont, N (> 0, ≤ peak_force): the sustained rating
  double time_constant = 30.0;     ///< τ_th, s (> 0)
  double derating_start = 0.7;     ///< θ_on, in [0, 1): where the clamp starts to fall
  /// Messages read "thermal_force_limit.continuous_force (5 N) must be <= peak_force (3 N)".
  void ValidateOrThrow() const;
};

struct ThermalForceLimitState {
  double load = 0.0;         ///< θ, fraction of the continuous rating (≥ 0)
  double force_limit = 0.0;  ///< F_lim for the next tick, N (set by MakeState and Apply)
  double max_load = 0.0;     ///< max θ so far
  unsigned long long derated_ticks = 0;  ///< ticks whose command was above F_lim(θ) < F_peak and was lowered
};

class ThermalForceLimit {
 public:
  /// Validates params and time_step (> 0, s). Throws common::ValidationError.
  ThermalForceLimit(const ThermalForceLimitParams& params, double time_step);
  ThermalForceLimitState MakeState() const noexcept;
  /// The clamp F_lim(θ), N.
  double ForceLimit(double load) const noexcept;
  /// The command limited to the current clamp (direction kept) while the motors are derated (F_lim < F_peak);
  /// otherwise unchanged (the device's own peak limit applies). noexcept, no allocation. Non-finite commands pass
  /// through untouched (the device reports them).
  Eigen::Vector3d Limit(const Eigen::Vector3d& f_a_command_M, ThermalForceLimitState* state) const noexcept;
  /// Books one tick of the force the device applied (N): θ and the next clamp.
  void Heat(const Eigen::Vector3d& f_a_applied_M, ThermalForceLimitState* state) const noexcept;
  const ThermalForceLimitParams& params() const noexcept { return params_; }

 private:
  const ThermalForceLimitParams params_;
  const double decay_;            // e^(−T/τ_th)
  const double one_minus_decay_;  // 1 − e^(−T/τ_th), via expm1
};

/// Any master device behind the thermal limit: each Step limits the command to F_lim(θ), steps the wrapped device
/// and books the force it applied. A derated tick reports force_saturated (the command was limited), so the
/// session counts it with the device's own saturation. Cool motors leave every command and result unchanged.
class ThermallyLimitedMasterDevice final : public MasterDevice {
 public:
  /// `inner` non-null; throws common::ValidationError for invalid params.
  ThermallyLimitedMasterDevice(std::unique_ptr<MasterDevice> inner, const ThermalForceLimitParams& params,
                               double time_step);
  MasterDeviceStatus Step(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M) noexcept override;
  const HapticDevice3State& handle() const noexcept override { return inner_->handle(); }
  const ThermalForceLimitState& thermal_state() const noexcept { return state_; }

 private:
  std::unique_ptr<MasterDevice> inner_;
  const ThermalForceLimit limit_;
  ThermalForceLimitState state_;
};

}  // namespace nanoteleop::teleop
