#pragma once
/// The linear two-port of each scaled bilateral controller and the stability bounds evaluated on it
/// (docs/models.md §9.3, §9.4, §10.2), from plain values: the controller's kind and gains, the scale factors, the
/// master device and the operator's hand. Shared by `nanoteleop analyze` and the stability_map experiment, which
/// take the values from a scenario (assembly/architecture_models.h).
///
/// Bounds on the felt stiffness K (N/m), T = loop_period_s (s):
///   Colgate–Schenkel: K < 2(b_m − |B|)/T, B = the controller's rendered damping (V17);
///   coupled stability of scheme (a): −k_h < K < b/τ + b²/m + k_h·b·τ/m with m = m_h + m_m,
///     b = b_h + b_m + the controller's loop damping, τ = τ_f + T (force filter lag + one tick) (V18).
/// The coupled bound is derived for scheme (a); for the other controllers it is evaluated with their loop damping.
/// Loop and rendered damping: b_v (force_reflecting), B_m (position_position; four_channel with the
/// differentiator), B_vc (virtual_coupling); four_channel with the slave's disturbance observer adds none: the slave
/// tracks α_p·p_MH stiffly, so C_m acts only on the vanishing tracking error and the hand, device, lag and
/// α_f·f_T_S form the loop of scheme (a) with b_v = 0 (both bounds: coupled with b = b_h + b_m, C–S 2·b_m/T).
///
/// Felt stiffness in contact (static, per axis), K' = α_f·α_p·k_e the scaled environment stiffness:
///   force_reflecting, four_channel: K = K';
///   position_position, virtual_coupling: K = K_c·K'/(K_c + K'), K_c = K_m resp. K_vc — the coupling spring in series
///     with the scaled environment, since the slave is force-driven by the same coupling at slave scale
///     (K_s = K_c/(α_f·α_p), session/slave_side.h step 2b; docs/models.md §9.3(b), (d): the felt stiffness is capped
///     by the coupling gain). γ_ff = 0 (the stability map's and the schema's case).
/// Validity: linear, continuous-time models; saturation, friction and quantisation are not in them.

#include <optional>

#include "teleop/analysis.h"
#include "teleop/controller.h"

namespace nanoteleop::teleop {

struct ControllerTwoPortParams {
  ControllerKind kind = ControllerKind::kForceReflecting;
  double alpha_p = 1.0;                 ///< slave metres per master metre
  double alpha_f = 1.0;                 ///< master newtons per slave newton
  double master_mass = 0.0;             ///< kg
  double master_damping = 0.0;          ///< N·s/m
  double virtual_damping = 0.0;         ///< force_reflecting, N·s/m
  double master_pd_stiffness = 0.0;     ///< position_position, four_channel, N/m
  double master_pd_damping = 0.0;       ///< position_position, four_channel, N·s/m
  double coupling_stiffness = 0.0;      ///< virtual_coupling, N/m
  double coupling_damping = 0.0;        ///< virtual_coupling, N·s/m
  double force_lag_s = 0.0;             ///< force filter lag τ_f, s
  double position_lag_s = 0.0;          ///< slave position lag τ_p, s (force_reflecting)
  /// four_channel: kObserver models the slave's disturbance observer at observer_bandwidth_hz (analysis.h (c)).
  AccelerationEstimate acceleration_estimate = AccelerationEstimate::kDifferentiator;
  double observer_bandwidth_hz = 0.0;   ///< f_o, Hz (kObserver)
};

struct ControllerTwoPort {
  HybridFunction h;
  PoleCondition poles = PoleCondition::kAssumed;
  double rendered_damping = 0.0;  ///< digital damping on the master, N·s/m (costs physical damping under C–S)
  double loop_damping = 0.0;      ///< damping the controller adds in the coupled (continuous) model, N·s/m
  double coupling_stiffness = 0.0;  ///< K_c in series with the scaled environment, N/m; 0 = none (K = K')
};

ControllerTwoPort MakeControllerTwoPort(const ControllerTwoPortParams& params);

/// The felt stiffness K (N/m) of the file comment for a scaled environment stiffness K' = α_f·α_p·k_e >= 0 (N/m).
double CalcFeltStiffness(const ControllerTwoPort& two_port, double scaled_environment_stiffness);
/// The largest K' whose felt stiffness stays below `max_felt_stiffness` (N/m, > 0); nullopt when every K' does
/// (a series coupling K_c <= max_felt_stiffness).
std::optional<double> CalcMaxScaledStiffness(const ControllerTwoPort& two_port, double max_felt_stiffness);

struct StabilityBoundsParams {
  double master_mass = 0.0;         ///< kg
  double master_damping = 0.0;      ///< N·s/m
  double operator_mass = 0.0;       ///< kg
  double operator_damping = 0.0;    ///< N·s/m
  double operator_stiffness = 0.0;  ///< N/m
  double loop_period_s = 0.0;       ///< T, s
  double force_lag_s = 0.0;         ///< τ_f, s
};

struct StabilityBounds {
  double colgate_schenkel_max_stiffness = 0.0;  ///< 2(b_m − |B|)/T, N/m
  StiffnessInterval coupled{};                  ///< open interval of felt stiffness, N/m
};

/// The two bounds of the file comment for `two_port`.
StabilityBounds CalcStabilityBounds(const StabilityBoundsParams& params, const ControllerTwoPort& two_port);

}  // namespace nanoteleop::teleop
