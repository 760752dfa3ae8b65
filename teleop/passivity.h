#pragma once
/// Scaled passivity observer / passivity controller (PO/PC), per axis (docs/models.md §9.4, §10.2; Hannaford & Ryu
/// 2002).
///
/// Observed network: everything between the master device port (force f_A_M on the handle, velocity v_MH) and the
/// environment port at the tip (force of the slave on the sample F_e = −f_T_S, velocity v_ST): controller,
/// communication and slave servo. The master-port effort entering that network is F_1 = −f_A_M (the reaction of
/// the actuator force; F_1 = F_h in the quasi-static limit, which is the F_h of §9.4). Energy in joules per axis,
/// at master scale:
///     E_obs(n) = ΔT·Σ_{k≤n} [F_1(k)·v_m(k) − (α_f/α_p)·F_e(k)·v_s(k)] + E_PC(n)
///              = ΔT·Σ_{k≤n} [−f_A_M(k)·v_MH(k) − (α_f/α_p)·(−f_T_S(k))·v_ST(k)] + E_PC(n),
/// where E_PC(n) = ΔT·Σ α(k)·v_m(k)² is what the PC has already dissipated. Without the α_f/α_p weight the
/// physical two-port is not passive (the environment's energy is amplified by the power scale ~1e14).
/// Ideal scaled teleoperator (f_A_M = α_f·f_T_S, v_ST = α_p·v_MH): both terms cancel, E_obs ≡ 0.
///
/// Passivity controller (impedance causality: velocity in, force out), each tick after the observer update:
///     α(n) = −E_obs(n)/(ΔT·v_m(n)²) if E_obs(n) < 0 and |v_m| > v_min, else 0;  α ≤ max_damping;
///     F_1'(n) = F_1(n) + α(n)·v_m(n)   ⇔   f_A_M'(n) = f_A_M(n) − α(n)·v_MH(n)   (added damping on the master);
///     E_obs(n) += ΔT·α(n)·v_m(n)²  (the dissipated energy is booked, so E_obs returns to ≥ 0 unless α saturates).
/// A saturated α (damping limit, e.g. below the explicit stability limit of the device 2·m/ΔT) or |v| ≤ v_min
/// leaves part of the deficit for later ticks (status kSaturated). Observer-only mode computes E_obs and leaves the
/// force untouched.
/// Units: forces N, velocities m/s, α N·s/m (master scale), energies J (master scale).

#include <string_view>

#include <Eigen/Core>

#include "scaling/scale_factors.h"

namespace nanoteleop::teleop {

/// The passivity layer of a session (`passivity.method`, docs/models.md §10.6):
///   kObserver       the one-port observer of this header, observe only (the force is untouched);
///   kOnePort        the same with its passivity controller (Hannaford–Ryu, on the received slave values);
///   kTwoPort        the two-port time-domain passivity approach on the delayed channel (teleop/two_port_passivity.h);
///   kWaveVariables  scaled wave variables (teleop/wave_variables.h; force-reflecting architecture only).
enum class PassivityMethod { kObserver, kOnePort, kTwoPort, kWaveVariables };

/// observer, one_port, two_port, wave_variables.
std::string_view PassivityMethodName(PassivityMethod method) noexcept;
/// The inverse; throws common::ValidationError naming passivity.method and the names allowed.
PassivityMethod ParsePassivityMethod(std::string_view name);

struct PassivityParams {
  scaling::ScaleFactors scales{};
  double sample_period_s = 1e-3;                                   ///< ΔT, s
  bool controller_enabled = true;                                  ///< false: observer only
  Eigen::Vector3d max_damping = Eigen::Vector3d::Constant(50.0);  ///< α limit per axis, N·s/m (> 0)
  double min_velocity = 1e-6;                                      ///< v_min, m/s (> 0)
  void ValidateOrThrow() const;
};

enum class PassivityStatus {
  kPassive,     ///< E_obs ≥ 0 before correction on every axis
  kDissipating, ///< the PC added damping and restored E_obs ≥ 0
  kSaturated,   ///< a deficit remains (α limit or v ≈ 0), or observer-only with E_obs < 0
  kInvalidInput ///< non-finite input: state unchanged, force passed through
};

struct PassivityState {
  Eigen::Vector3d energy_J = Eigen::Vector3d::Zero();            ///< E_obs per axis, J (includes E_PC)
  Eigen::Vector3d dissipated_J = Eigen::Vector3d::Zero();        ///< E_PC per axis, J
  Eigen::Vector3d min_energy_J = Eigen::Vector3d::Zero();        ///< min over ticks of E_obs after correction, J
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();             ///< α of the last tick, N·s/m
};

struct PassivityOutput {
  PassivityStatus status = PassivityStatus::kPassive;
  Eigen::Vector3d f_A_M = Eigen::Vector3d::Zero();  ///< corrected master actuator force, N
};

class ScaledPassivityController {
 public:
  explicit ScaledPassivityController(const PassivityParams& params);
  /// One tick: `f_A_M` is the controller's master force for this tick; `v_MH`, `f_T_S`, `v_ST` the measurements
  /// used for it (slave values as received). noexcept, no allocation.
  PassivityOutput Update(const Eigen::Vector3d& f_A_M, const Eigen::Vector3d& v_MH, const Eigen::Vector3d& f_T_S,
                         const Eigen::Vector3d& v_ST, PassivityState* state) const noexcept;
  const PassivityParams& params() const noexcept { return params_; }

 private:
  const PassivityParams params_;
  const Eigen::Vector3d power_scale_;  // α_f/α_p
};

}  // namespace nanoteleop::teleop
