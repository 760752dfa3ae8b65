#pragma once
/// JKR adhesive elastic contact of spheres [Johnson, Kendall & Roberts, Proc. R. Soc. A 324, 301 (1971);
/// Johnson, Contact Mechanics §5.5; docs/models.md §3].
///
/// Parametric in the contact radius a (m):
///   δ(a) = a²/R − √(2πWa/E*)                    indentation, m
///   F(a) = 4E*a³/(3R) − √(8πWE*a³)              load, N (> 0 repulsive)
///   a³(F) = (R/K)[F + 3πWR + √(6πWRF + (3πWR)²)]  stable (large-a) root under load control
///   zero-load radius a0 = (6πWR²/K)^{1/3}
///   pull-off, load control:         F_c = −(3/2)πWR at a_c = a0/4^{1/3}
///   pull-off, displacement control: F = −(5/6)πWR at a_d = a0/36^{1/3}, δ_d = −3a_d²/R  [docs/models.md §3: moderate]
/// K = (4/3)E*; E* (Pa), R (m), W (J/m²).
/// Stiffness: dF/dδ = (dF/da)/(dδ/da) with dF/da = 4E*a²/R − (3/2)√(8πWE*a), dδ/da = 2a/R − (1/2)√(2πW/(E*a)).
///
/// Branch: for indentation δ the functions take the large-a root, the branch that is stable under displacement
/// control. It exists for δ >= δ_d (< 0): on approach the contact snaps in at δ = 0 to a = (2πWR²/E*)^{1/3} with
/// F = −(4/3)πWR; on retraction it persists down to δ_d, where dF/dδ → −∞. Which of the two applies at δ_d < δ < 0
/// is hysteretic state the caller owns (ContactBranchState in contact/contact_model.h). Below δ_d the functions
/// return `in_contact = false`. For W = 0 they reduce to Hertz.
/// Validity: λ > 5 (compliant, strongly adhering contacts), a ≪ R.
/// Templates: T = double or ceres::Jet. The radius is solved in double and refined by one Newton step in T, so
/// Jet derivatives (with respect to δ and to E*, R, W) follow the implicit-function theorem.

#include <cmath>
#include <optional>

#include "common/physical_constants.h"
#include "contact/contact_solution.h"
#include "contact/hertz.h"

namespace nanoteleop::contact {

/// Which pull-off a JKR contact shows: under a controlled load, or under controlled (rigid) displacement.
enum class JkrControl { kLoad, kDisplacement };

/// δ(a) = a²/R − √(2πWa/E*), m.
template <typename T>
T CalcJkrIndentationFromRadius(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                               const T& contact_radius) {
  using std::sqrt;
  return contact_radius * contact_radius / radius -
         sqrt(2.0 * common::kPi * work_of_adhesion * contact_radius / reduced_modulus);
}

/// F(a) = 4E*a³/(3R) − √(8πWE*a³), N.
template <typename T>
T CalcJkrForceFromRadius(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                         const T& contact_radius) {
  using std::sqrt;
  const T a3 = contact_radius * contact_radius * contact_radius;
  return 4.0 * reduced_modulus * a3 / (3.0 * radius) -
         sqrt(8.0 * common::kPi * work_of_adhesion * reduced_modulus * a3);
}

/// Zero-load radius a0 = (6πWR²/K)^{1/3}, m.
template <typename T>
T CalcJkrZeroLoadRadius(const T& reduced_modulus, const T& radius, const T& work_of_adhesion) {
  using std::cbrt;
  return cbrt(6.0 * common::kPi * work_of_adhesion * radius * radius / ((4.0 / 3.0) * reduced_modulus));
}

/// Stable-branch contact radius under load F (load control), m; 0 below the pull-off load −(3/2)πWR.
template <typename T>
T CalcJkrContactRadiusFromLoad(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                               const T& load) {
  using std::cbrt;
  using std::sqrt;
  const T three_pi_w_r = 3.0 * common::kPi * work_of_adhesion * radius;
  const T discriminant = 6.0 * common::kPi * work_of_adhesion * radius * load + three_pi_w_r * three_pi_w_r;
  if (discriminant < 0.0) return T(0.0);
  return cbrt(radius / ((4.0 / 3.0) * reduced_modulus) * (load + three_pi_w_r + sqrt(discriminant)));
}

/// Pull-off force, N (negative): −(3/2)πWR (load control) or −(5/6)πWR (displacement control).
template <typename T>
T CalcJkrPullOffForce(const T& radius, const T& work_of_adhesion, JkrControl control = JkrControl::kLoad) {
  const double coefficient = control == JkrControl::kLoad ? 1.5 : 5.0 / 6.0;
  return -coefficient * common::kPi * work_of_adhesion * radius;
}

/// Contact radius at pull-off, m: a0/4^{1/3} (load control) or a0/36^{1/3} (displacement control).
template <typename T>
T CalcJkrPullOffRadius(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                       JkrControl control = JkrControl::kLoad) {
  using std::cbrt;
  const double divisor = control == JkrControl::kLoad ? 4.0 : 36.0;
  return CalcJkrZeroLoadRadius(reduced_modulus, radius, work_of_adhesion) / cbrt(divisor);
}

/// δ_d = −3a_d²/R, m: the lowest indentation of the displacement-stable branch (where the contact separates
/// under displacement control).
template <typename T>
T CalcJkrMinimumIndentation(const T& reduced_modulus, const T& radius, const T& work_of_adhesion) {
  const T a_d = CalcJkrPullOffRadius(reduced_modulus, radius, work_of_adhesion, JkrControl::kDisplacement);
  return -3.0 * a_d * a_d / radius;
}

namespace internal {
/// Large root a of δ(a) = δ in double (Newton on b = √a from above; the residual is convex in b, so the iterates
/// decrease monotonically onto the root). std::nullopt when δ < δ_d (no contact). Requires W > 0.
std::optional<double> SolveJkrContactRadius(double reduced_modulus, double radius, double work_of_adhesion,
                                            double indentation);
}  // namespace internal

/// JKR force, stiffness dF/dδ and contact radius at indentation δ on the displacement-stable branch.
template <typename T>
ContactSolution<T> CalcJkrContact(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                                  const T& indentation) {
  using std::sqrt;
  if (!(work_of_adhesion > 0.0)) return CalcHertzContact(reduced_modulus, radius, indentation);
  ContactSolution<T> out;
  const std::optional<double> a_double =
      internal::SolveJkrContactRadius(internal::ScalarValue(reduced_modulus), internal::ScalarValue(radius),
                                      internal::ScalarValue(work_of_adhesion), internal::ScalarValue(indentation));
  if (!a_double) return out;
  const T c = sqrt(2.0 * common::kPi * work_of_adhesion / reduced_modulus);  // √(2πW/E*)
  // One Newton step in T from the converged double root: the value is unchanged (residual ~ 0) and the Jet part
  // becomes da = −(∂r/∂p dp − dδ)/(∂r/∂a), the implicit-function derivative.
  const T a0(*a_double);
  const T sqrt_a0 = sqrt(a0);
  const T residual = a0 * a0 / radius - c * sqrt_a0 - indentation;
  const T a = a0 - residual / (2.0 * a0 / radius - 0.5 * c / sqrt_a0);
  const T sqrt_a = sqrt(a);
  const T d_delta_da = 2.0 * a / radius - 0.5 * c / sqrt_a;
  const T d_force_da = 4.0 * reduced_modulus * a * a / radius -
                       1.5 * sqrt(8.0 * common::kPi * work_of_adhesion * reduced_modulus * a);
  out.in_contact = true;
  out.contact_radius = a;
  out.force = CalcJkrForceFromRadius(reduced_modulus, radius, work_of_adhesion, a);
  out.stiffness = d_force_da / d_delta_da;
  return out;
}

}  // namespace nanoteleop::contact
