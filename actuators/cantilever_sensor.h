#pragma once
/// AFM cantilever as a force sensor: optical-lever (optical beam deflection, OBD) read-out of the normal deflection
/// and of the torsion (friction) channel, detector noise, ADC quantisation [docs/models.md §7].
///
/// Normal channel:
///   end slope of an end-loaded beam     θ = 3δ/(2L)                           rad   (CalcEndSlope)
///   vertical photodiode difference      V_n = δ/S_def + V_off,n + σ_n·ξ_n     V     (S_def = InvOLS, m/V; OBD senses
///                                       the slope, so S_def is a static calibration from a contact slope on a rigid
///                                       sample and holds for end-loaded static bending only)
///   ADC (mid-tread, ±V_range, b bits)   LSB = 2·V_range/2^b,  code = clamp(round(V/LSB), −2^(b−1), 2^(b−1) − 1)
///                                       (round half away from zero; zero volts is a code level)
///   reported deflection and force       δ_r = code·LSB·S_def,   F_n = k·δ_r   (N)
/// Lateral (friction) channel, torque about the beam axis from the lateral force at the tip apex, lever arm
/// h = tip height + t/2 (cantilever_beam.h):
///   torsion angle                       φ = F_lat·h/k_φ = F_lat/(k_lat·h)      rad   (k_lat = k_φ/h²)
///   lateral photodiode difference       V_l = φ/S_φ + V_off,l + σ_l·ξ_l        V     (S_φ, rad/V: its own sensitivity;
///                                       for one detector with equal angular gain S_φ = S_θ = 3·S_def/(2L))
///   reported angle and force            φ_r = code·LSB·S_φ,   F_lat = k_lat·h·φ_r
/// The detector offsets are not removed (an uncompensated photodiode offset reads as deflection, as on a real
/// instrument; the caller zeroes the signal with a free-air reading if wanted).
///
/// Sign: δ = z_tip − z_base, so F_n = k·δ_r is the tip–sample force at static equilibrium, F < 0 attractive
/// (docs/conventions.md). F_lat > 0 along the sensor's +y axis produces φ > 0 and V_l > 0.
/// Units: SI (m, N, rad, V, N/m); ADC codes are integers.
/// Validity: quasi-static read-out (the photodiode sees the static slope–deflection relation; no detector
/// bandwidth, no dynamic mode-shape correction, cf. the 0.817 OBD factor in cantilever_beam.h), small angles,
/// linear photodiode response inside the ADC range. Reference: docs/models.md §7 (OBD, InvOLS, k·S_def·ΔV);
/// Meyer & Amer, APL 53, 1045 (1988); default parameters docs/models.md §12 (InvOLS 50 nm/V, 16-bit ADC, k 0.2 N/m).
///
/// Models constant, state outside: the params are validated once; the per-sample read-out is noexcept and does not
/// allocate; the detector-noise generators live in `CantileverSensorState`, owned by the caller.

#include <cstdint>

#include "actuators/cantilever_beam.h"
#include "common/random.h"

namespace nanoteleop::actuators {

/// Optical lever (laser + quadrant photodiode) and its detector noise.
struct OpticalLeverParams {
  double inverse_sensitivity = 50e-9;  ///< S_def = InvOLS, m/V (> 0): normal deflection per volt.
  /// S_φ, rad/V (> 0): torsion angle per volt of the lateral signal. Default 3·S_def/(2L) for the 450 µm lever.
  double lateral_inverse_sensitivity = 3.0 * 50e-9 / (2.0 * 450e-6);
  double normal_noise_rms = 0.0;   ///< σ_n, V (>= 0): gaussian detector noise on V_n (no §12 value; instrument-set).
  double lateral_noise_rms = 0.0;  ///< σ_l, V (>= 0).
  double normal_offset = 0.0;      ///< V_off,n, V (finite).
  double lateral_offset = 0.0;     ///< V_off,l, V (finite).

  /// Messages read "optical_lever.inverse_sensitivity (-50 nm/V) must be > 0".
  void ValidateOrThrow() const;
};

/// Analogue-to-digital converter shared by both channels.
struct AdcParams {
  int bits = 16;             ///< b, in [2, 32].
  double input_range = 10.0;  ///< V_range, V (> 0): the input span is ±V_range.

  /// Messages read "adc.bits (1) must be in [2, 32]".
  void ValidateOrThrow() const;
};

struct CantileverSensorParams {
  double normal_spring_constant = 0.2;  ///< k, N/m (> 0): calibrated normal stiffness (data-sheet value, §12).
  /// k_lat = k_φ/h², N/m (> 0), at the tip apex. Default: CalcLateralSpringConstant(CantileverBeamParams{}).
  double lateral_spring_constant = 75.231481481481481;
  double tip_lever_arm = 16e-6;  ///< h = tip height + t/2, m (> 0): torque arm of the lateral force.
  OpticalLeverParams optical_lever;
  AdcParams adc;

  /// Validates the fields and the nested structs ("cantilever_sensor.normal_spring_constant (0 N/m) must be > 0").
  void ValidateOrThrow() const;
};

/// Sensor params for a beam: k = CalcNormalSpringConstant, k_lat = CalcLateralSpringConstant, h = tip height + t/2,
/// and (when `lateral_inverse_sensitivity_from_slope`) S_φ = 3·S_def/(2L). Validates the result.
CantileverSensorParams MakeCantileverSensorParams(const CantileverBeamParams& beam,
                                                  const OpticalLeverParams& optical_lever = {},
                                                  const AdcParams& adc = {},
                                                  bool lateral_inverse_sensitivity_from_slope = true);

/// θ = 3δ/(2L), rad: end slope of a cantilever of length L (m) under an end load giving end deflection δ (m).
constexpr double CalcEndSlope(double deflection, double length) { return 1.5 * deflection / length; }

/// Angular inverse sensitivity S_θ = 3·S_def/(2L), rad/V, of an OBD calibrated as S_def (m/V) on a lever of length L.
constexpr double CalcAngularInverseSensitivity(double inverse_sensitivity, double length) {
  return 1.5 * inverse_sensitivity / length;
}

/// Status bits of a reading (bitwise or).
namespace sensor_flags {
inline constexpr std::uint32_t kNone = 0;
inline constexpr std::uint32_t kNormalClipped = 1u << 0;   ///< V_n outside the ADC range; code saturated.
inline constexpr std::uint32_t kLateralClipped = 1u << 1;  ///< V_l outside the ADC range; code saturated.
inline constexpr std::uint32_t kNonFiniteInput = 1u << 2;  ///< NaN/inf deflection or force; that code set to 0.
}  // namespace sensor_flags

/// One ADC conversion.
struct AdcSample {
  std::int64_t code = 0;  ///< In [−2^(b−1), 2^(b−1) − 1].
  double voltage = 0.0;   ///< code·LSB, V.
  bool clipped = false;   ///< Input beyond the range (saturated code).
  bool non_finite = false;  ///< Input was NaN or inf (code 0).
};

/// LSB = 2·V_range/2^b, V.
double CalcAdcLsb(const AdcParams& adc) noexcept;
/// Mid-tread quantisation of `voltage` (V); see the file comment.
AdcSample QuantizeAdc(const AdcParams& adc, double voltage) noexcept;

/// What the instrument reports, after the photodiode and the ADC.
struct ForceSensorReading {
  double normal_force = 0.0;    ///< F_n = k·δ_r, N (< 0 attractive).
  double lateral_force = 0.0;   ///< F_lat = k_lat·h·φ_r, N.
  double deflection = 0.0;      ///< δ_r, m.
  double torsion_angle = 0.0;   ///< φ_r, rad.
  double normal_voltage = 0.0;  ///< Quantised V_n, V.
  double lateral_voltage = 0.0;  ///< Quantised V_l, V.
  std::int64_t normal_code = 0;   ///< ADC code of V_n.
  std::int64_t lateral_code = 0;  ///< ADC code of V_l.
  std::uint32_t flags = sensor_flags::kNone;  ///< sensor_flags bits.
};

/// Detector-noise streams, one per channel, owned by the caller.
struct CantileverSensorState {
  common::RandomGenerator normal_noise;
  common::RandomGenerator lateral_noise;
};

/// State with substreams "sensor.normal_detector" and "sensor.lateral_detector" of `scenario_rng`.
CantileverSensorState MakeCantileverSensorState(const common::RandomGenerator& scenario_rng) noexcept;

/// φ = F_lat/(k_lat·h), rad, for a lateral force (N) at the tip apex.
double CalcTorsionAngle(const CantileverSensorParams& params, double lateral_force) noexcept;

/// Read-out of a true deflection δ (m) and lateral tip force F_lat (N). Draws one normal from each noise stream
/// (always, also when σ = 0, so stream positions do not depend on the noise level). noexcept, no allocation.
ForceSensorReading ReadForceSensor(const CantileverSensorParams& params, double deflection, double lateral_force,
                                   CantileverSensorState& state) noexcept;

/// Noise-free read-out (σ and the state ignored): the deterministic transfer, for calibration and tests.
ForceSensorReading ReadForceSensorNoiseless(const CantileverSensorParams& params, double deflection,
                                            double lateral_force) noexcept;

}  // namespace nanoteleop::actuators
