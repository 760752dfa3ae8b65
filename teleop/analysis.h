#pragma once
/// Frequency-domain and stability analysis of the scaled bilateral architectures (docs/models.md §9.3, §9.4, §10.1,
/// §10.2). Offline tools (may allocate). One axis at a time: α_p, α_f are that axis's factors.
/// Two-port convention of teleop/two_port.h: [F_h; −v_s] = H·[v_m; F_e], F_e = −f_T_S, s = jω.
/// Mechanical blocks: Z_m = m_m·s + b_m (master), Z_s = m_s·s + b_s (slave), C = B + K/s (PD in velocity form).
///
/// h-parameters (derived here from the block equations; each reduces to the §9.3 expressions):
///  (a) force reflecting: master Z_m·v_m = F_h − α_f·H_f·F_e − b_v·v_m; slave servo (Z_s + C_s)·v_s = α_p·C_s·v_m − F_e
///        h11 = Z_m + b_v,  h12 = α_f·H_f,  h21 = −α_p·C_s/(Z_s + C_s),  h22 = 1/(Z_s + C_s);
///      ideal position slave x_s = G_p·α_p·x_m (G_p = 1/(τ_p·s + 1)):  h21 = −α_p·G_p, h22 = 0.
///  (b) position–position: master Z_m·v_m = F_h + C_m·(v_s/α_p − v_m), slave as (a)
///        h11 = Z_m + C_m·Z_s/(Z_s + C_s),  h12 = C_m/(α_p·(Z_s + C_s)),  h21 = −α_p·C_s/(Z_s + C_s),
///        h22 = 1/(Z_s + C_s)     (force scale at DC: h12 → K_m/(α_p·K_s)).
///  (c) four-channel (Lawrence): (Z_m + C_m)v_m = (1 + C6)F_h − C2·F_e − C4·v_s,  (Z_s + C_s)v_s = C1·v_m + C3·F_h − (1 + C5)F_e.
///      With Z_cm = Z_m + C_m, Z_cs = Z_s + C_s, D = (1 + C6)·Z_cs − C3·C4:
///        h11 = (Z_cm·Z_cs + C1·C4)/D,  h12 = (C2·Z_cs − (1 + C5)·C4)/D,
///        h21 = −(C1·(1 + C6) + C3·Z_cm)/D,  h22 = ((1 + C5)(1 + C6) − C2·C3)/D.
///      The scaled transparency gains C1 = α_p(Z_s + C_s), C2 = α_f, C3 = 1/α_f, C4 = −(Z_m + C_m)/α_p give exactly
///      H = [[0, α_f], [−α_p, 0]]. The realisable channels (teleop/controller.h (c)) use model impedances
///      Ẑ = m̂·s·F_a(s) + b̂ with the filtered differentiator F_a = 1/(s/ω_a + 1) and m̂ = (1 + mass_error)·m, and the
///      force filter H_f on C2 and C3: C1 = α_p(C_s + Ẑ_s), C2 = α_f·H_f, C3 = H_f/α_f, C4 = −(C_m + Ẑ_m)/α_p.
///      With the slave's disturbance observer (acceleration_estimate = observer, teleop/controller.h (c)) the stage
///      removes Q·F_e, Q = ω_o/(s + ω_o), and no acceleration is differentiated: C1 = α_p(C_s + b̂_s), C2 = α_f·H_f,
///      C3 = 0, C4 = −C_m/α_p, C5 = −Q, C6 = 0. Then at low frequency h11 → Z_m (the device's own impedance is
///      felt), h12 → α_f, h21 → −α_p, h22 → 0 (the slave is stiff against the environment).
///  (d) virtual coupling: master Z_m·v_m = F_h − C_vc(v_m − v_s/α_p) − γ_ff·α_f·H_f·F_e, slave as (a)
///        h11 = Z_m + C_vc·Z_s/(Z_s + C_s),  h12 = γ_ff·α_f·H_f + C_vc/(α_p·(Z_s + C_s)),
///        h21 = −α_p·C_s/(Z_s + C_s),  h22 = 1/(Z_s + C_s).
/// Pole condition (i) of Llewellyn from structure: in (a), (b), (d) the only poles of h11, h22 are the roots of
/// s·(Z_s + C_s) = m_s·s² + (b_s + B_s)·s + K_s (Hurwitz iff all coefficients > 0, or m_s = 0 and the first-order
/// remainder has positive coefficients) and the filter poles −1/τ; (c) is reported as kAssumed unless the exact
/// transparency gains are used (then h11 = h22 = 0).
///
/// Stability bounds:
///  - Colgate–Schenkel (sampled wall, ZOH, period T): passive iff b > K·T/2 + |B|  →  K_max = 2(b − |B|)/T (V17).
///  - Abbott–Okamura with encoder quantization Δ and Coulomb friction f_c: K ≤ min(2b/T, 2f_c/Δ).
///  - Coupled stability of (a) with mass m, damping b, hand stiffness k_h, first-order lag τ:
///      m·τ·s³ + (m + b·τ)·s² + (b + k_h·τ)·s + (k_h + K) = 0, Routh:  −k_h < K < b/τ + b²/m + k_h·b·τ/m   (V18).
///
/// Z-width (§10.1, §10.2) of a device (m_d, b_d) at loop period T per control mode (master_control.h):
///   open-loop impedance:   Z_min = m_d·s + b_d;  K_max = 2(b_d − |B|)/T;  Z_max = Z_min + B + K_max/s.
///   closed-loop impedance (handle force sensor, gain K_F): (m_d·s + b_d)/(1 + K_F) = F_h/v − Z_rendered, so
///       Z_min = (m_d·s + b_d)/(1 + K_F); the sampled wall now works against the apparent damping b_d/(1 + K_F):
///       K_max = 2(b_d/(1 + K_F) − |B|)/T;  Z_max = Z_min + B + K_max/s   (ideal, unsampled force sensor assumed).
///   closed-loop admittance (virtual Z_v = M_v·s + B_v, inner PD C_p = K_d + K_p/s):
///       Z_min = Z_v·(Z_d + C_p)/(Z_v + C_p) (free space, F_e = 0; → Z_v inside the inner-loop bandwidth);
///       stiffest rendering = the inner loop holding x_d: Z_max = Z_d + K_d + K_p,eff/s with
///       K_p,eff = min(K_p, 2(b_d − K_d)/T) (Colgate–Schenkel applied to the sampled inner PD).
///   width ratio |Z_max|/|Z_min| per frequency.

#include <vector>

#include "teleop/master_control.h"
#include "teleop/two_port.h"

namespace nanoteleop::teleop {

// --- architectures ----------------------------------------------------------------------------------------------

struct ForceReflectingModel {
  double alpha_p = 1e-6;          ///< m/m
  double alpha_f = 1e8;           ///< N/N
  double master_mass = 0.1;       ///< m_m, kg
  double master_damping = 0.5;    ///< b_m, N·s/m
  double virtual_damping = 0.5;   ///< b_v, N·s/m
  double force_lag_s = 0.0;       ///< τ_f of H_f = 1/(τ_f·s + 1), s (0: H_f = 1)
  bool ideal_position_slave = false;  ///< true: x_s = G_p·α_p·x_m, h22 = 0
  double position_lag_s = 0.0;        ///< τ_p of G_p = 1/(τ_p·s + 1), s
  double slave_mass = 1e-6;       ///< m_s, kg
  double slave_damping = 1e-5;    ///< b_s, N·s/m
  double servo_stiffness = 0.4;   ///< K_s, N/m
  double servo_damping = 1e-3;    ///< B_s, N·s/m
};

struct PositionPositionModel {
  double alpha_p = 1e-6;
  double master_mass = 0.1, master_damping = 0.5;            ///< kg, N·s/m
  double master_pd_stiffness = 40.0, master_pd_damping = 1.0;  ///< K_m N/m, B_m N·s/m
  double slave_mass = 1e-6, slave_damping = 1e-5;            ///< kg, N·s/m
  double slave_pd_stiffness = 0.4, slave_pd_damping = 1e-3;  ///< K_s N/m, B_s N·s/m
};

struct FourChannelGains {
  Complex c1{}, c2{}, c3{}, c4{}, c5{}, c6{};
};

struct FourChannelModel {
  double alpha_p = 1e-6, alpha_f = 1e8;
  double master_mass = 0.2, master_damping = 0.5;              ///< true Z_m
  double slave_mass = 1e-6, slave_damping = 1e-5;              ///< true Z_s
  double master_pd_stiffness = 100.0, master_pd_damping = 5.0; ///< C_m
  double slave_pd_stiffness = 0.4, slave_pd_damping = 1e-3;    ///< C_s
  double mass_error = 0.0;                 ///< m̂ = (1 + mass_error)·m in both model impedances
  double acceleration_filter_rad_s = 0.0;  ///< ω_a of F_a; 0: exact differentiation
  double slave_force_observer_rad_s = 0.0; ///< ω_o of the slave's disturbance observer; 0: none (the model masses)
  double force_lag_s = 0.0;                ///< τ_f of H_f on C2, C3; 0: none
};

struct VirtualCouplingModel {
  double alpha_p = 1e-6, alpha_f = 1e8;
  double master_mass = 0.1, master_damping = 0.5;
  double coupling_stiffness = 300.0, coupling_damping = 2.0;  ///< K_vc N/m, B_vc N·s/m
  double feedforward_fraction = 0.0;                         ///< γ_ff
  double force_lag_s = 0.0;
  double slave_mass = 1e-6, slave_damping = 1e-5;
  double servo_stiffness = 0.4, servo_damping = 1e-3;
};

HybridParameters CalcForceReflectingH(const ForceReflectingModel& model, Complex s);
HybridParameters CalcPositionPositionH(const PositionPositionModel& model, Complex s);
/// General Lawrence four-channel h-parameters from the blocks and the six channels at s.
HybridParameters CalcFourChannelH(Complex z_m, Complex z_s, Complex c_m, Complex c_s, const FourChannelGains& gains);
/// The exact scaled transparency gains at s (C5 = C6 = 0).
FourChannelGains CalcScaledTransparentGains(const FourChannelModel& model, Complex s);
/// The realisable gains at s (model masses, filtered differentiator, force filter); equals the exact ones for
/// mass_error = 0, acceleration_filter_rad_s = 0, force_lag_s = 0.
FourChannelGains CalcRealisedFourChannelGains(const FourChannelModel& model, Complex s);
HybridParameters CalcFourChannelH(const FourChannelModel& model, Complex s);
HybridParameters CalcVirtualCouplingH(const VirtualCouplingModel& model, Complex s);

HybridFunction AsHybridFunction(const ForceReflectingModel& model);
HybridFunction AsHybridFunction(const PositionPositionModel& model);
HybridFunction AsHybridFunction(const FourChannelModel& model);
HybridFunction AsHybridFunction(const VirtualCouplingModel& model);

PoleCondition CalcPoleCondition(const ForceReflectingModel& model);
PoleCondition CalcPoleCondition(const PositionPositionModel& model);
PoleCondition CalcPoleCondition(const FourChannelModel& model);
PoleCondition CalcPoleCondition(const VirtualCouplingModel& model);

/// −3 dB bandwidth (rad/s) of the slave position loop C_s/(Z_s + C_s): the lowest ω where its magnitude falls
/// below 1/√2 (log scan over [1e-3, 1e9] rad/s, then bisection to 1e-10 relative). +inf if it never does.
double CalcSlaveServoBandwidth(double slave_mass, double slave_damping, double servo_stiffness, double servo_damping);

// --- stability bounds -------------------------------------------------------------------------------------------

/// 2(b − |B|)/T, N/m (≤ 0 when |B| ≥ b: no stiffness is passive).
double CalcColgateSchenkelMaxStiffness(double device_damping, double sample_period_s, double virtual_damping = 0.0);
/// min(2b/T, 2f_c/Δ), N/m.
double CalcAbbottOkamuraMaxStiffness(double device_damping, double sample_period_s, double coulomb_friction_N,
                                     double quantization_m);

struct StiffnessInterval {
  double lower = 0.0;  ///< N/m (exclusive)
  double upper = 0.0;  ///< N/m (exclusive)
};
/// −k_h < K < b/τ + b²/m + k_h·b·τ/m (scheme (a), §9.4).
StiffnessInterval CalcCoupledStabilityInterval(double mass, double damping, double hand_stiffness, double lag_s);
/// Routh–Hurwitz for a3·s³ + a2·s² + a1·s + a0 (a3 > 0): all roots in the open LHP.
bool IsHurwitzCubic(double a3, double a2, double a1, double a0);

// --- Z-width ------------------------------------------------------------------------------------------------------

struct ZWidthParams {
  MasterControlMode mode = MasterControlMode::kOpenLoopImpedance;
  double device_mass = 0.1;       ///< m_d, kg
  double device_damping = 0.5;    ///< b_d, N·s/m
  double sample_period_s = 1e-3;  ///< T, s
  double wall_damping = 0.0;      ///< B of the rendered wall, N·s/m
  double force_gain = 0.0;        ///< K_F (closed-loop impedance)
  double virtual_mass = 0.5, virtual_damping = 5.0;     ///< M_v kg, B_v N·s/m (admittance)
  double inner_stiffness = 5000.0, inner_damping = 2.0; ///< K_p N/m, K_d N·s/m (admittance)
};

struct ZWidthPoint {
  double omega = 0.0;  ///< rad/s
  Complex z_min{};     ///< N·s/m
  Complex z_max{};     ///< N·s/m
  double ratio = 0.0;  ///< |Z_max|/|Z_min|
};

/// The stiffest passive wall (or inner-loop stiffness for admittance) of the mode, N/m.
double CalcZWidthMaxStiffness(const ZWidthParams& params);
Complex CalcZMin(const ZWidthParams& params, double omega);
Complex CalcZMax(const ZWidthParams& params, double omega);
std::vector<ZWidthPoint> CalcZWidth(const ZWidthParams& params, const std::vector<double>& omegas);

}  // namespace nanoteleop::teleop
