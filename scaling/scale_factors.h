#pragma once
/// Scale factors of scaled bilateral teleoperation, named by direction (docs/models.md §9.1).
///
/// Convention (stated once, used everywhere):
///   p_ST = slave_meters_per_master_meter ∘ p_MH        (position: master handle H in master frame M →
///                                                       tip T in stage frame S; α_p ≪ 1)
///   f_H_M = master_newtons_per_tip_newton ∘ f_T_S      (force: tip force in S → force rendered at the handle in M;
///                                                       α_f ≫ 1)
/// per axis (x, y, z), ∘ = element-wise product. Axes of M and S are aligned (z away from the sample on both).
/// Derived: impedance scale Z_t/Z_e = α_f·α_p (stiffness felt at the hand per stiffness at the tip) and power
/// scale P_m/P_s = α_f/α_p. ESRF PiANHO: α_p = 1e-6, α_f = 1e8 → 1 mm at the hand moves the tip 1 nm and 1 nN is felt
/// as 0.1 N; impedance ×100, power ×1e14 (V15, V16).
/// Units: α_p in m/m (dimensionless), α_f in N/N (dimensionless).

#include <Eigen/Core>

namespace nanoteleop::scaling {

struct ScaleFactors {
  /// α_p per axis: slave metres per master metre. docs/models.md §12 default: 1e-5 in x, y; 1e-6 in z.
  Eigen::Vector3d slave_meters_per_master_meter{1e-5, 1e-5, 1e-6};
  /// α_f per axis: master newtons per tip newton. Default 1e8.
  Eigen::Vector3d master_newtons_per_tip_newton{1e8, 1e8, 1e8};

  /// α_f·α_p per axis: felt stiffness (N/m at the hand) per tip stiffness (N/m).
  Eigen::Vector3d ImpedanceScale() const {
    return master_newtons_per_tip_newton.cwiseProduct(slave_meters_per_master_meter);
  }
  /// α_f/α_p per axis: master power per slave power.
  Eigen::Vector3d PowerScale() const {
    return master_newtons_per_tip_newton.cwiseQuotient(slave_meters_per_master_meter);
  }
  /// Throws common::ValidationError unless every factor is finite and > 0
  /// ("scaling.slave_meters_per_master_meter.z (0) must be > 0").
  void ValidateOrThrow() const;
};

}  // namespace nanoteleop::scaling
