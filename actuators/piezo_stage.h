#pragma once
/// XYZ piezo nanopositioning stage: per-axis range limits, open-loop or closed-loop operation, fixed-rate
/// per-tick stepping [docs/models.md §6, §12, V12].
///
/// Per axis (positions in m along the axis, voltages in V; the stage reports piezo extension, the plant maps it
/// to the sample-frame Z of docs/conventions.md):
///   command        p_c = clamp(p, range_min, range_max)               (saturation → flags)
///   feed-forward   u_ff = p_c/d_p, or u_ff = Γ⁻¹[p_c] (exact inverse Prandtl–Ishlinskii, fitted at construction to
///                  the axis' Bouc–Wen loop between max(voltage_min, range_min/d_p) and min(voltage_max,
///                  range_max/d_p); compensates hysteresis, not creep)
///   open loop      u = clamp(u_ff, voltage_min, voltage_max)
///   closed loop    e = p_c − y_s,  y_s = q·round(x/q) (sensor, noise-free, optional resolution q; q = 0: ideal)
///                  u = clamp(u_ff + (k̃_P·e + I)/d_p, voltage_min, voltage_max),   I ← I + k̃_I·e·dt
///                  (discrete PI; anti-windup by conditional integration: I is frozen while u is saturated and e
///                  pushes further into the limit). k̃_P = k_P·d_p (dimensionless), k̃_I = k_I·d_p (1/s).
///   plant          x_h = d_p·u − h (Bouc–Wen, piezo_hysteresis.h) → x_c = creep chain[x_h] (Kelvin–Voigt chain
///                  fitted at construction to the log law of γ, piezo_creep.h; γ = 0: none)
///                  → x = G[x_c], G(s) = ω_n²/(s² + 2ζω_n s + ω_n²) (exact ZOH, piezo_dynamics.h)
///   ideal closed loop  x = G[p_c]: the §12 reference stage (closed loop as a second-order system), no hysteresis/creep.
/// Order within a tick (dt fixed at construction): the controller reads the sensor at the start of the tick,
/// the voltage is held over [t, t + dt] (ZOH), and the outputs are the plant at t + dt.
/// Defaults (docs/models.md §12): XY 0–100 µm, Z 0–10 µm; −20…120 V (usual low-voltage amplifier range, headroom for
/// the closed loop); d_p = range/100 V, so a 0–100 V cycle gives the V14 Bouc–Wen loop (12.5 %); creep γ = 0.015;
/// XY dynamics 500 Hz, ζ = 0.7, Z 2 kHz, ζ = 0.7. With the explicit closed loop the overall bandwidth is set by
/// the PI gains (default crossover ≈ 100 Hz XY, 400 Hz Z), below the mechanical mode.
/// Validity: the models of the three headers above; axes uncoupled (no cross-talk, no Abbe errors).

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "actuators/piezo_creep.h"
#include "actuators/piezo_dynamics.h"
#include "actuators/piezo_hysteresis.h"
#include "actuators/piezo_status.h"
#include "common/physical_constants.h"

namespace nanoteleop::actuators {

enum class PiezoAxisMode : std::uint8_t {
  kOpenLoop,          ///< Voltage from the feed-forward only; hysteresis and creep show.
  kClosedLoop,        ///< Sensor + discrete PI around the open-loop plant.
  kIdealClosedLoop,   ///< x = G[p_c] only (docs/models.md §12 reference stage).
};

/// Bits of StageOutput::flags (per axis).
enum PiezoStageFlag : std::uint32_t {
  kStageFlagNone = 0,
  kStageFlagCommandBelowRange = 1u << 0,  ///< p < range_min, clamped.
  kStageFlagCommandAboveRange = 1u << 1,  ///< p > range_max, clamped.
  kStageFlagVoltageAtMinimum = 1u << 2,   ///< u clamped to voltage_min.
  kStageFlagVoltageAtMaximum = 1u << 3,   ///< u clamped to voltage_max.
  kStageFlagNonFiniteCommand = 1u << 4,   ///< p not finite: the whole tick was rejected.
};

struct PiezoAxisParams {
  PiezoAxisMode mode = PiezoAxisMode::kClosedLoop;
  double range_min = 0.0;          ///< m.
  double range_max = 100e-6;       ///< m, > range_min.
  double voltage_min = -20.0;      ///< V.
  double voltage_max = 120.0;      ///< V, > voltage_min.
  BoucWenParams hysteresis{1e-6, 0.3, 0.02, 0.01};  ///< d_p = 1 µm/V (100 µm per 100 V); A, B, Γ of V14.
  LogCreepParams creep{};          ///< γ = 0.015, t0 = 0.1 s; γ = 0 disables creep.
  SecondOrderParams dynamics{500.0, 0.7};
  double sensor_resolution = 0.0;  ///< q, m, >= 0 (0: no quantisation).
  double proportional_gain = 0.3;  ///< k̃_P = k_P·d_p, dimensionless, >= 0.
  double integral_rate = 2.0 * common::kPi * 100.0;  ///< k̃_I = k_I·d_p, 1/s, >= 0.
  bool anti_windup = true;
  bool inverse_feedforward = false;       ///< Use the fitted inverse PI instead of p/d_p.
  int feedforward_operator_count = 16;    ///< Play operators of the fitted PI, in [1, kMaxPlayOperators].

  /// `name` prefixes the messages, e.g. "piezo_stage.z.range_max (-1 µm) must be > range_min (0 m)".
  void ValidateOrThrow(const char* name = "piezo_axis") const;
};

/// Z axis defaults: 0–10 µm, d_p = 0.1 µm/V, 2 kHz, integral rate 2π·400 1/s.
PiezoAxisParams MakeDefaultZAxisParams();

struct PiezoStageParams {
  std::array<PiezoAxisParams, 3> axes{PiezoAxisParams{}, PiezoAxisParams{}, MakeDefaultZAxisParams()};  ///< x, y, z.

  void ValidateOrThrow() const;
};

struct StageCommand {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, per axis.
};

struct PiezoAxisState {
  BoucWenState hysteresis;
  KelvinVoigtCreepState creep;
  SecondOrderState dynamics;
  PrandtlIshlinskiiState feedforward;  ///< Plays of the inverse PI (if used).
  double integrator = 0.0;             ///< I, m.
};

/// Caller-owned; value-initialised = at rest, 0 V, virgin hysteresis, relaxed creep.
struct PiezoStageState {
  std::array<PiezoAxisState, 3> axes{};
  double time = 0.0;  ///< s, advanced by dt per accepted tick.
};

struct StageOutput {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           ///< x at t + dt, m.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           ///< ẋ at t + dt, m/s.
  Eigen::Vector3d measured_position = Eigen::Vector3d::Zero();  ///< sensor reading of x(t + dt), m.
  Eigen::Vector3d voltage = Eigen::Vector3d::Zero();            ///< u applied over the tick, V (nominal p_c/d_p in
                                                                ///< kIdealClosedLoop).
  std::array<std::uint32_t, 3> flags{};                         ///< PiezoStageFlag bits per axis.
};

class PiezoStage {
 public:
  /// Validates, fits the creep chains and (if requested) the inverse PI operators, discretises the dynamics for
  /// the fixed step dt (s). Throws common::ValidationError. Setup-time: allocates.
  PiezoStage(const PiezoStageParams& params, double time_step);

  /// One tick. noexcept, allocation-free. A non-finite command component rejects the tick
  /// (kNonFiniteInput, state untouched, that axis flagged kStageFlagNonFiniteCommand in `output->flags`).
  PiezoStatus Step(const StageCommand& command, PiezoStageState* state, StageOutput* output) const noexcept;

  const PiezoStageParams& params() const { return params_; }
  double time_step() const { return time_step_; }
  /// The inverse PI of axis i (operator_count 0 unless inverse_feedforward).
  const PrandtlIshlinskiiParams& feedforward_inverse(int axis) const {
    return axes_[static_cast<std::size_t>(axis)].inverse;
  }
  const KelvinVoigtCreepParams& creep_chain(int axis) const {
    return axes_[static_cast<std::size_t>(axis)].creep.params();
  }

 private:
  struct Axis {
    SecondOrderStepper dynamics;
    KelvinVoigtCreepStepper creep;
    PrandtlIshlinskiiParams inverse;
  };

  PiezoStageParams params_;
  double time_step_;
  std::vector<Axis> axes_;
};

}  // namespace nanoteleop::actuators
