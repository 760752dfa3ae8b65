#pragma once
/// Design helper for the scale factors of one axis: docs/models.md §9.5 ("Choosing α_p and α_f") [R].
///
/// Position scale α_p (slave m per master m) is the smaller of
///   (1a) tip resolution:  α_p ≤ Δx_tip,target / Δx_enc        (one encoder count moves the tip ≤ the target);
///   (1b) piezo range:     α_p ≤ Z_piezo / W_master             (a full master stroke stays inside the piezo).
/// A slave stroke α_p·W_master shorter than the piezo range means indexing (clutching) is needed to reach it all.
/// Force scale α_f (master N per tip N) is the smallest of
///   (2) force range:  α_f ≤ F_dev / F_adh,   F_dev = peak or continuous device force (pull-off is a transient, so
///                     the peak rating is the default; continuous gives "full pull-off rendering", §9.5 step 2);
///   (3) noise:        α_f ≤ F_detect / F_noise,rms  (felt thermal noise below the human detection threshold);
///   (4) stiffness:    α_f ≤ K_max / (α_p·k_c),  K_max = min(K_device, 2b/T, b/τ)  (device rating, Colgate–Schenkel
///                     sampled-data passivity bound at loop period T with device damping b, coupled-stability
///                     bound b/τ for a slave/force lag τ; §9.4, V17).
/// Each proposed factor is optionally rounded *down* to the 1–2–5 series (1.2e8 → 1e8), so every constraint still
/// holds. Reported: the binding constraint of each factor, the felt contact stiffness α_f·α_p·k_c (the felt
/// stiffness is bounded by k_c in contact, §9.2), felt pull-off α_f·F_adh, felt noise α_f·F_noise, tip resolution
/// α_p·Δx_enc and slave stroke α_p·W_master.
/// Thermal force noise: if not given, F_noise = √(k_B·T·k_c) (equipartition, k_c·⟨δ²⟩ = k_B·T; docs/models.md §7, V11).
/// Worked case (§9.5 step 5): Omni-class device (3 N peak, 0.9 N continuous, 1 N/mm, b = 0.5 N·s/m at 1 kHz,
/// 0.055 mm), k_c = 0.2 N/m, 25 nN pull-off, 20 pN noise, 0.1 nm target tip resolution →
/// α_p = 1e-6, α_f = 1e8, K_felt = 20 N/m, pull-off felt 2.5 N, noise 2 mN, tip resolution 0.055 nm.
/// Units: SI for every field. Validity: one axis, linear scaling, quasi-static contact (felt stiffness k_c-bounded).

#include <cstdint>

namespace nanoteleop::scaling {

enum class AdhesionForceRating : std::uint8_t {
  kPeak = 0,    ///< Felt pull-off must fit in the device's peak force.
  kContinuous,  ///< Felt pull-off must fit in the continuous force (full pull-off rendering).
};

struct ScalingDesignInputs {
  // Master device (docs/models.md §9.2, §12; Omni-class values [L, approximate]).
  double master_workspace = 0.07;          ///< W_master, m: usable handle travel along the axis.
  double encoder_resolution = 55e-6;       ///< Δx_enc, m.
  double peak_force = 3.0;                 ///< N.
  double continuous_force = 0.9;           ///< N, ≤ peak_force.
  double device_max_stiffness = 1000.0;    ///< K_device, N/m (published rating, 1 N/mm).
  double device_damping = 0.5;             ///< b, N·s/m (physical damping, for 2b/T).
  double loop_rate = 1000.0;               ///< 1/T, Hz.
  double slave_lag_time_constant = 0.0;    ///< τ, s; 0 = ignore the b/τ bound.
  double force_detection_threshold = 0.02; ///< F_detect, N: "tens of mN" [L, approximate], §9.5 step 3.
  AdhesionForceRating adhesion_rating = AdhesionForceRating::kPeak;
  // Slave and task.
  double cantilever_stiffness = 0.2;       ///< k_c, N/m (§12 contact lever).
  double expected_adhesion = 25e-9;        ///< F_adh, N, pull-off magnitude (> 0).
  double thermal_noise_force_rms = 0.0;    ///< F_noise, N; 0 = √(k_B·T·k_c).
  double temperature = 298.15;             ///< K, for the default thermal noise.
  double piezo_range = 10e-6;              ///< Z_piezo, m (§12 Z stage).
  double target_tip_resolution = 0.1e-9;   ///< Δx_tip,target, m.
  bool round_to_preferred = true;          ///< Round the proposal down to the 1–2–5 series.

  /// Messages read "scaling_design.cantilever_stiffness (0 N/m) must be > 0".
  void ValidateOrThrow() const;
};

enum class PositionScaleConstraint : std::uint8_t { kTipResolution = 0, kPiezoRange };
enum class ForceScaleConstraint : std::uint8_t { kAdhesionForce = 0, kNoise, kStiffness };
enum class StiffnessLimit : std::uint8_t { kDeviceRating = 0, kSampledDataPassivity, kSlaveLag };

struct ScalingDesign {
  double slave_meters_per_master_meter = 0.0;  ///< α_p proposed (or evaluated).
  double master_newtons_per_tip_newton = 0.0;  ///< α_f proposed (or evaluated).
  PositionScaleConstraint position_binding = PositionScaleConstraint::kTipResolution;
  ForceScaleConstraint force_binding = ForceScaleConstraint::kAdhesionForce;
  StiffnessLimit stiffness_limit = StiffnessLimit::kDeviceRating;  ///< Which term sets K_max.
  // Bounds (before rounding).
  double max_alpha_p_resolution = 0.0;  ///< (1a).
  double max_alpha_p_range = 0.0;       ///< (1b).
  double max_alpha_f_force = 0.0;       ///< (2).
  double max_alpha_f_noise = 0.0;       ///< (3).
  double max_alpha_f_stiffness = 0.0;   ///< (4), for the chosen α_p.
  double max_renderable_stiffness = 0.0;  ///< K_max, N/m.
  // Consequences of the chosen factors.
  double thermal_noise_force_rms = 0.0;   ///< N at the tip (given or computed).
  double felt_contact_stiffness = 0.0;    ///< α_f·α_p·k_c, N/m.
  double felt_pull_off_force = 0.0;       ///< α_f·F_adh, N.
  double felt_noise_rms = 0.0;            ///< α_f·F_noise, N.
  double tip_resolution = 0.0;            ///< α_p·Δx_enc, m.
  double slave_stroke = 0.0;              ///< α_p·W_master, m.
  bool needs_indexing = false;            ///< slave_stroke < piezo_range.
  bool pull_off_exceeds_continuous = false;
  bool pull_off_exceeds_peak = false;
  bool stiffness_exceeds_limit = false;   ///< felt_contact_stiffness > K_max.
  bool noise_detectable = false;          ///< felt_noise_rms > F_detect.
};

/// Largest value of the 1–2–5 series {1, 2, 5}·10^n not above x > 0.
double RoundDownToPreferred(double x) noexcept;

/// √(k_B·T·k_c), N: rms thermal force noise of a lever of stiffness k_c (N/m) at temperature T (K).
double CalcThermalForceNoiseRms(double cantilever_stiffness, double temperature) noexcept;

/// Proposes α_p, α_f (header comment). Validates the inputs (throws common::ValidationError).
ScalingDesign ProposeScaleFactors(const ScalingDesignInputs& inputs);

/// Bounds and consequences for given α_p, α_f (> 0); binding = the tightest bound. Validates (throws).
ScalingDesign EvaluateScaleFactors(const ScalingDesignInputs& inputs, double slave_meters_per_master_meter,
                                   double master_newtons_per_tip_newton);

}  // namespace nanoteleop::scaling
