#pragma once
/// The three control modes of a haptic master device (docs/models.md §10.1), as per-tick laws, per axis.
///
/// Device: m_d·ẍ + b_d·ẋ (+ F_fric) = f_H + f_A, with f_A = f_A_M the actuator force on the handle and f_H = f_H_M
/// the hand force on the handle (both along +axes of M). §10.1 writes the actuator force as opposing the user,
/// F_a,§10.1 = −f_A; here every force is along the axes, and the force to be felt is the display force
/// f_D = f_display_M (the force the hand should receive, e.g. α_f·f_T_S from the teleoperator, or a virtual wall;
/// in §10.1's notation f_D = −F_e).
///
///  kOpenLoopImpedance   f_A = f_D.  The hand feels f_D plus the device's own m_d·ẍ + b_d·ẋ + F_fric.
///  kClosedLoopImpedance f_A = f_D + K_F·(f_D + f_H)  (handle force sensor; §10.1: F_a = F_e + K_F(F_e − F_h)).
///                       Then (m_d·ẍ + b_d·ẋ)/(1 + K_F) = f_H + f_D: apparent inertia and friction ÷ (1 + K_F).
///  kClosedLoopAdmittance virtual admittance M_v·ẍ_d + B_v·ẋ_d = f_H + f_D, and a stiff inner position loop
///                       f_A = K_p·(x_d − x) + K_d·(ẋ_d − ẋ).
///                       Discretised semi-implicitly (unconditionally stable for any M_v, B_v > 0, T):
///                         v_d(n+1) = (M_v·v_d(n) + T·(f_H + f_D))/(M_v + T·B_v),  x_d(n+1) = x_d(n) + T·v_d(n+1).
///                       The display force is whatever the caller evaluated for this tick (e.g. at x_d(n)).
/// A closed-loop mode without a valid hand force falls back (impedance: open loop; admittance: x_d, v_d hold and
/// the inner loop keeps the handle there) and reports kMissingHandleForce.
/// Units: N, m, m/s, kg, N·s/m, N/m; T in s.

#include <Eigen/Core>
#include <string_view>

namespace nanoteleop::teleop {

enum class MasterControlMode { kOpenLoopImpedance, kClosedLoopImpedance, kClosedLoopAdmittance };

/// "open_loop_impedance", "closed_loop_impedance", "closed_loop_admittance" (the master.control_mode values).
std::string_view MasterControlModeName(MasterControlMode mode) noexcept;
/// The mode of a name of MasterControlModeName; throws common::ValidationError for any other.
MasterControlMode ParseMasterControlMode(std::string_view name);

struct MasterControlParams {
  MasterControlMode mode = MasterControlMode::kOpenLoopImpedance;
  double sample_period_s = 1e-3;   ///< T, s
  double force_gain = 2.0;         ///< K_F (closed-loop impedance), dimensionless, >= 0
  double virtual_mass = 0.5;       ///< M_v, kg (admittance), > 0
  double virtual_damping = 5.0;    ///< B_v, N·s/m (admittance), >= 0
  double inner_stiffness = 5000.0; ///< K_p, N/m (admittance inner loop), >= 0
  double inner_damping = 20.0;     ///< K_d, N·s/m (admittance inner loop), >= 0
  void ValidateOrThrow() const;
};

struct MasterControlInput {
  Eigen::Vector3d p_MH = Eigen::Vector3d::Zero();        ///< m
  Eigen::Vector3d v_MH = Eigen::Vector3d::Zero();        ///< m/s
  Eigen::Vector3d f_H_M = Eigen::Vector3d::Zero();       ///< N, hand on handle (sensor)
  bool has_handle_force = false;
  Eigen::Vector3d f_display_M = Eigen::Vector3d::Zero(); ///< N, force the hand should feel
};

struct MasterControlState {
  Eigen::Vector3d p_desired = Eigen::Vector3d::Zero();  ///< x_d, m (admittance)
  Eigen::Vector3d v_desired = Eigen::Vector3d::Zero();  ///< ẋ_d, m/s
  bool initialised = false;                            ///< false: x_d starts at the first measured p_MH
};

enum class MasterControlStatus { kOk, kMissingHandleForce, kInvalidInput };

struct MasterControlOutput {
  MasterControlStatus status = MasterControlStatus::kOk;
  Eigen::Vector3d f_A_M = Eigen::Vector3d::Zero();  ///< N
};

class MasterControlLaw {
 public:
  explicit MasterControlLaw(const MasterControlParams& params);
  MasterControlOutput Update(const MasterControlInput& input, MasterControlState* state) const noexcept;
  const MasterControlParams& params() const noexcept { return params_; }

 private:
  const MasterControlParams params_;
};

}  // namespace nanoteleop::teleop
