#pragma once
/// Kinematics of a Phantom-type 3-DOF haptic display (Mihelj & Podobnik 2012, ch. 4, eqs. 4.8–4.27;
/// docs/models.md §10.1). Joint variables q = [q1 q2 q3]ᵀ (rad): q1 base rotation, q2 first link, q3 the parallelogram-
/// driven second link (its angle enters as q3 − q2). c_i = cos q_i, s_i = sin q_i; link lengths l1, l2 (m).
/// Kinematic frame K = the frame aligned with the end effector in the reference pose q = 0 (p(0) = 0); in K, y is
/// vertical (up) and z points toward the user (book convention).
///   Forward (4.8):  p = [ s1·(l1·c2 + l2·s3),  l2 − l2·c3 + l1·s2,  −l1 + c1·(l1·c2 + l2·s3) ]ᵀ
///                   R = R_y(q1)·R_x(q3), i.e. RPY angles φ = [0, q1, q3]ᵀ (4.21–4.22)
///   Inverse (4.10–4.19): q1 = atan2(p_x, p_z + l1);  ρ = √(p_x² + (p_z + l1)²);
///                   r = √(ρ² + (p_y − l2)²);  β = atan2(p_y − l2, ρ);  γ = acos((l1² + r² − l2²)/(2·l1·r));
///                   q2 = γ + β;  α = acos((l1² + l2² − r²)/(2·l1·l2));  q3 = q2 + α − π/2.
///   Translational Jacobian (4.24), ṗ = J_P·q̇, with A = l1·c2 + l2·s3:
///                   J_P = [[ c1·A, −l1·s1·s2, l2·s1·c3 ], [ 0, l1·c2, l2·s3 ], [ −s1·A, −l1·c1·s2, l2·c1·c3 ]]
///   Rotational part (4.26): φ̇ = J_φ·q̇, J_φ = [[0,0,0],[1,0,0],[0,0,1]];  analytic Jacobian J_A = [J_P; J_φ] (4.27).
///   Statics: τ = J_Pᵀ·F (N·m per joint for an end-effector force F in K, N) by virtual work (F·δp = τ·δq).
///   Singularity: det J_P = l1·l2·A·cos(q2 − q3) (derived by cofactor expansion); singular when A = 0 (handle on
///   the q1 axis: ρ = 0) or |q3 − q2| = π/2 (arm stretched or folded, r = l1 + l2 or |l1 − l2|). The measure
///   w = |A·cos(q2 − q3)|/g_max ∈ [0, 1] is reported. Derivation of g_max: with δ = q3 − q2, max over q2 of A is r
///   (arm horizontal), r² = c + 2k·sin δ (c = l1² + l2², k = l1·l2), so g² = (c + 2k·s)(1 − s²) with s = sin δ,
///   maximal at 3k·s² + c·s − k = 0, s* = (√(c² + 12k²) − c)/(6k) (s* = 1/3 and g_max = 8l/(3√3) for l1 = l2 = l).
/// Validity of the inverse: the configuration branch with ρ = A > 0 (handle in front of the q1 axis) and
/// |q3 − q2| < π/2 (γ > 0, the elbow branch of the book); it returns kOutOfReach for r outside
/// [|l1 − l2|, l1 + l2] and kSingular for ρ = 0. Units: m, rad, N, N·m. Default l1 = l2 = 0.14 m (Phantom Premium
/// 1.0, Çavuşoğlu et al. 2002). Frame to the master base M (z up, away from the sample): x_M = x_K, y_M = −z_K,
/// z_M = y_K (`kRotation_MK`), so p_MH = R_MK·p.

#include <cstdint>

#include <Eigen/Core>

namespace nanoteleop::teleop {

enum class PhantomStatus : std::uint8_t {
  kOk = 0,
  kOutOfReach,      ///< r ∉ [|l1 − l2|, l1 + l2]: no solution; output untouched.
  kSingular,        ///< ρ = 0 (q1 undefined) or a torque mapping through a singular J_P.
  kNonFiniteInput,  ///< NaN/inf input; output untouched.
};

struct PhantomKinematicsParams {
  double link1_length = 0.14;  ///< l1, m (> 0).
  double link2_length = 0.14;  ///< l2, m (> 0).

  /// Messages read "phantom_kinematics.link1_length (0 m) must be > 0".
  void ValidateOrThrow() const;
};

/// R_MK: K (book: y up, z toward the user) → M (z up). p_M = R_MK·p_K.
Eigen::Matrix3d PhantomRotationMK() noexcept;

/// p(q) (4.8), m, in K.
Eigen::Vector3d CalcPhantomPosition(const PhantomKinematicsParams& params, const Eigen::Vector3d& q) noexcept;

/// R(q) (4.8): orientation of the end effector in K.
Eigen::Matrix3d CalcPhantomRotation(const Eigen::Vector3d& q) noexcept;

/// q(p) (4.10–4.19) on the book's branch; `*q` written only on kOk.
PhantomStatus CalcPhantomInverse(const PhantomKinematicsParams& params, const Eigen::Vector3d& p,
                                 Eigen::Vector3d* q) noexcept;

/// J_P(q) (4.24), m/rad.
Eigen::Matrix3d CalcPhantomTranslationalJacobian(const PhantomKinematicsParams& params,
                                                 const Eigen::Vector3d& q) noexcept;

/// J_φ (4.26), constant.
Eigen::Matrix3d CalcPhantomRotationalJacobian() noexcept;

/// J_A = [J_P; J_φ] (4.27).
Eigen::Matrix<double, 6, 3> CalcPhantomAnalyticJacobian(const PhantomKinematicsParams& params,
                                                        const Eigen::Vector3d& q) noexcept;

/// τ = J_Pᵀ·F (N·m) for an end-effector force F in K (N).
Eigen::Vector3d CalcPhantomJointTorques(const PhantomKinematicsParams& params, const Eigen::Vector3d& q,
                                        const Eigen::Vector3d& force_K) noexcept;

/// det J_P = l1·l2·(l1·c2 + l2·s3)·cos(q2 − q3), m³.
double CalcPhantomJacobianDeterminant(const PhantomKinematicsParams& params, const Eigen::Vector3d& q) noexcept;

/// w = |A·cos(q2 − q3)|/g_max ∈ [0, 1] (header comment); 0 at a singularity, 1 at the best-conditioned pose.
double CalcPhantomSingularityMeasure(const PhantomKinematicsParams& params, const Eigen::Vector3d& q) noexcept;

}  // namespace nanoteleop::teleop
