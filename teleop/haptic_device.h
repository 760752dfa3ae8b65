#pragma once
/// Impedance-type haptic master: a back-drivable mass driven by the hand and by the actuator (docs/models.md §9.2,
/// book eq. 4.1 with F_f = viscous + Coulomb):
///   m·ẍ + b·ẋ + F_c·sgn(ẋ) = F_h + F_a,        |F_a| ≤ F_max (the command is saturated)
/// Sign: x, F_h, F_a all positive along the same axis of the master frame M (z away from the sample); F_h is the
/// force of the hand on the handle, F_a the actuator force on the handle (F_a = +α_f·F̂_s for force reflection).
/// Integration over one tick of length T with the applied force F = F_h + F_a held constant (zero-order hold),
/// exact for the linear part (τ = m/b):
///   v⁺ = v∞ + (v − v∞)·e^(−T/τ),  x⁺ = x + v∞·T + (v − v∞)·τ·(1 − e^(−T/τ)),  v∞ = (F − F_c·sgn)/b.
/// Coulomb friction, stiction-safe (Karnopp-type, no smoothing, no chattering): a device at rest stays at rest
/// while |F| ≤ F_c; a moving device whose velocity would cross zero within the tick stops exactly at the crossing
/// time t* (closed form) and rests for the remainder of the tick (so a reversal under |F| > F_c starts one tick
/// late, ≤ T of lag). With F_c = 0 the step is exact for any T.
/// End stops: the true position is confined to [travel_lower, travel_upper]; hitting a stop zeroes the velocity
/// (inelastic, reported as kAtEndStop).
/// Sensing: encoder quantisation x_meas = Δ·round(x/Δ) (|error| ≤ Δ/2; Δ = 0: ideal encoder); velocity estimate =
/// backward difference (x_meas⁺ − x_meas)/T through a first-order low-pass v̂⁺ = v̂ + a·(v_raw − v̂),
/// a = 1 − e^(−2π·f_c·T) (exact ZOH discretisation of 1/(s/ω_c + 1)).
/// Units: SI per field. Defaults: docs/models.md §12 master (m 0.1 kg, b 0.5 N·s/m, F_max 3 N peak, 1 kHz) with
/// Omni-class sensing [L, approximate]: Δ = 0.055 mm; velocity filter 50 Hz (a common choice, not sourced).
/// Validity: rigid handle, one dominant mass; friction per axis.
/// State lives in the caller's `HapticDeviceState`; the device object is constant (cached coefficients).
/// `HapticDevice3` is the 3-DOF Cartesian point-mass version used by the 3-D loop: three independent axes with the
/// same m, b, F_c, and the actuator force saturated by its Euclidean norm (direction kept, as devices publish one
/// force limit) or per axis.

#include <cstdint>

#include <Eigen/Core>

#include "scaling/workspace_box.h"
#include "teleop/device_limits.h"

namespace nanoteleop::teleop {

enum class DeviceStatus : std::uint8_t {
  kOk = 0,
  kForceSaturated,  ///< The actuator command exceeded the force limit and was saturated.
  kAtEndStop,       ///< The handle reached an end stop (takes precedence over kForceSaturated).
  kNonFiniteInput,  ///< NaN/inf force; the state is untouched.
};

struct HapticDeviceParams {
  double mass = 0.1;                    ///< m, kg (> 0).
  double damping = 0.5;                 ///< b, N·s/m (> 0).
  double coulomb_friction = 0.0;        ///< F_c, N (≥ 0).
  double max_force = 3.0;               ///< F_max, N (> 0): actuator saturation.
  double encoder_resolution = 55e-6;    ///< Δ, m (≥ 0; 0 = ideal encoder).
  double velocity_filter_cutoff = 50.0; ///< f_c, Hz (> 0).
  double travel_lower = -0.035;         ///< m, lower end stop.
  double travel_upper = 0.035;          ///< m, upper end stop (> travel_lower).

  /// Messages read "haptic_device.mass (0 kg) must be > 0".
  void ValidateOrThrow() const;
};

struct HapticDeviceState {
  double position = 0.0;           ///< x, m (true).
  double velocity = 0.0;           ///< ẋ, m/s (true).
  double acceleration = 0.0;       ///< mean ẍ over the last tick, (v⁺ − v)/T, m/s².
  double measured_position = 0.0;  ///< x_meas, m (quantised).
  double velocity_estimate = 0.0;  ///< v̂, m/s (filtered backward difference).
  double actuator_force = 0.0;     ///< F_a applied in the last tick after saturation, N.
};

class HapticDevice {
 public:
  /// Validates params and time_step (> 0) and caches the exponentials; throws common::ValidationError.
  HapticDevice(const HapticDeviceParams& params, double time_step);

  /// At rest at `position` (m), measurement consistent with it.
  HapticDeviceState MakeState(double position) const noexcept;

  /// One tick with hand force F_h (N) and actuator command F_a (N). noexcept, no allocation.
  DeviceStatus Step(double hand_force, double actuator_command, HapticDeviceState* state) const noexcept;

  /// Δ·round(x/Δ), m.
  double Quantize(double position) const noexcept;

  const HapticDeviceParams& params() const { return params_; }
  double time_step() const { return time_step_; }

 private:
  HapticDeviceParams params_;
  double time_step_;
  double tau_;              // m/b
  double decay_;            // e^(−T/τ)
  double one_minus_decay_;  // 1 − e^(−T/τ), via expm1
  double filter_gain_;      // a
};

struct HapticDevice3Params {
  double mass = 0.1;                    ///< m, kg (> 0), isotropic.
  double damping = 0.5;                 ///< b, N·s/m (> 0), isotropic.
  double coulomb_friction = 0.0;        ///< F_c, N (≥ 0), per axis.
  double max_force = 3.0;               ///< F_max, N (> 0).
  bool saturate_by_norm = true;         ///< true: |F_a| ≤ F_max; false: |F_a,i| ≤ F_max per axis.
  double encoder_resolution = 55e-6;    ///< Δ, m (≥ 0), per axis.
  double velocity_filter_cutoff = 50.0; ///< f_c, Hz (> 0).
  scaling::WorkspaceBox workspace{};    ///< End stops of p_MH, m, in M.

  /// max_force = peak_force, encoder_resolution and workspace from published limits; m, b, F_c as given here.
  static HapticDevice3Params FromLimits(const HapticDeviceLimits& limits);

  /// Messages read "haptic_device3.max_force (0 N) must be > 0".
  void ValidateOrThrow() const;
};

struct HapticDevice3State {
  Eigen::Vector3d p_MH = Eigen::Vector3d::Zero();               ///< m, true handle position in M.
  Eigen::Vector3d v_MH = Eigen::Vector3d::Zero();               ///< m/s, true velocity.
  Eigen::Vector3d a_MH = Eigen::Vector3d::Zero();               ///< m/s², mean over the last tick.
  Eigen::Vector3d measured_p_MH = Eigen::Vector3d::Zero();      ///< m, quantised.
  Eigen::Vector3d velocity_estimate = Eigen::Vector3d::Zero();  ///< m/s, filtered.
  Eigen::Vector3d f_a_M = Eigen::Vector3d::Zero();              ///< N, actuator force applied (saturated).
};

class HapticDevice3 {
 public:
  HapticDevice3(const HapticDevice3Params& params, double time_step);

  HapticDevice3State MakeState(const Eigen::Vector3d& p_MH) const noexcept;

  /// Dynamics + sensing (quantised Cartesian encoder). noexcept, no allocation.
  DeviceStatus Step(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M,
                    HapticDevice3State* state) const noexcept;

  /// Dynamics only (true p, v, a and the applied f_a_M); the measurement is left for `UpdateMeasurement`.
  DeviceStatus StepDynamics(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M,
                            HapticDevice3State* state) const noexcept;

  /// Stores a new measured position (m) and updates the filtered velocity estimate. For devices whose encoders
  /// are not Cartesian (e.g. the Phantom's joint encoders) the caller supplies the measured position.
  void UpdateMeasurement(const Eigen::Vector3d& measured_p_MH, HapticDevice3State* state) const noexcept;

  /// Per-axis Δ·round(x/Δ), m.
  Eigen::Vector3d Quantize(const Eigen::Vector3d& p) const noexcept;

  /// The saturated actuator force for a command (N), and whether it was saturated.
  Eigen::Vector3d SaturateForce(const Eigen::Vector3d& f_a_command_M, bool* saturated) const noexcept;

  const HapticDevice3Params& params() const { return params_; }
  double time_step() const { return time_step_; }

 private:
  HapticDevice3Params params_;
  double time_step_;
  double tau_;
  double decay_;
  double one_minus_decay_;
  double filter_gain_;
};

}  // namespace nanoteleop::teleop
