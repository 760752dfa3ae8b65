#pragma once
/// Hertz and DMT sphere-on-flat (or sphere–sphere via the effective radius) contact laws.
///
/// Hertz [H. Hertz 1882; Johnson, Contact Mechanics §4.2; docs/models.md §3]:
///   a³ = 3FR/(4E*),  δ = a²/R,  F(δ) = (4/3)E*·√R·δ^{3/2},  k_n = dF/dδ = 2aE*,  p0 = 3F/(2πa²).
/// DMT [Derjaguin, Muller & Toporov, JCIS 53, 314 (1975); Maugis' reading]: the Hertz profile plus a constant
/// adhesive load acting outside the contact:
///   a³ = (R/K)(F + 2πRW),  δ = a²/R,  F(δ) = (4/3)E*·√R·δ^{3/2} − 2πRW,  pull-off F_c = −2πRW.
///
/// Symbols and units: E* reduced modulus (Pa), R effective radius (m), W work of adhesion (J/m²), K = (4/3)E*,
/// δ indentation (m, > 0 compresses), a contact radius (m), F load (N, > 0 repulsive), k_n (N/m).
/// Sign: F > 0 pushes the bodies apart; the DMT adhesion −2πRW is attractive.
/// Branch: contact exists for δ >= 0; for δ < 0 these functions return `in_contact = false` and zeros (the DMT
/// attraction outside contact belongs to the van der Waals law of a DMT-M composite, docs/models.md §2.4).
/// Validity: a ≪ R, linear elastic; DMT for a Maugis parameter λ < 0.1 (stiff, weakly adhering contacts).
/// Templates: T = double or ceres::Jet (every argument may carry derivatives).

#include <cmath>

#include "common/physical_constants.h"
#include "contact/contact_solution.h"

namespace nanoteleop::contact {

/// Hertz force, stiffness and contact radius at indentation δ.
template <typename T>
ContactSolution<T> CalcHertzContact(const T& reduced_modulus, const T& radius, const T& indentation) {
  using std::sqrt;
  ContactSolution<T> out;
  if (indentation < 0.0) return out;
  out.in_contact = true;
  if (indentation == 0.0) return out;  // zero force, stiffness and radius (avoids √0 derivatives for Jets)
  const T a = sqrt(radius * indentation);
  out.contact_radius = a;
  out.force = (4.0 / 3.0) * reduced_modulus * a * indentation;  // (4/3)E*√R δ^{3/2}
  out.stiffness = 2.0 * reduced_modulus * a;
  return out;
}

/// DMT force, stiffness and contact radius at indentation δ (Hertz − 2πRW for δ >= 0).
template <typename T>
ContactSolution<T> CalcDmtContact(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                                  const T& indentation) {
  ContactSolution<T> out = CalcHertzContact(reduced_modulus, radius, indentation);
  if (out.in_contact) out.force = out.force - 2.0 * common::kPi * radius * work_of_adhesion;
  return out;
}

/// Hertz contact radius a = (3FR/(4E*))^{1/3} for a load F >= 0 (0 for F <= 0), m.
template <typename T>
T CalcHertzContactRadiusFromLoad(const T& reduced_modulus, const T& radius, const T& load) {
  using std::cbrt;
  if (!(load > 0.0)) return T(0.0);
  return cbrt(3.0 * load * radius / (4.0 * reduced_modulus));
}

/// Hertz indentation δ = a²/R under load F, m.
template <typename T>
T CalcHertzIndentationFromLoad(const T& reduced_modulus, const T& radius, const T& load) {
  const T a = CalcHertzContactRadiusFromLoad(reduced_modulus, radius, load);
  return a * a / radius;
}

/// Hertz maximum (central) pressure p0 = 3F/(2πa²), Pa (0 for F <= 0).
template <typename T>
T CalcHertzMaxPressure(const T& reduced_modulus, const T& radius, const T& load) {
  if (!(load > 0.0)) return T(0.0);
  const T a = CalcHertzContactRadiusFromLoad(reduced_modulus, radius, load);
  return 3.0 * load / (2.0 * common::kPi * a * a);
}

/// DMT contact radius a = ((R/K)(F + 2πRW))^{1/3}, m; 0 below the pull-off load.
template <typename T>
T CalcDmtContactRadiusFromLoad(const T& reduced_modulus, const T& radius, const T& work_of_adhesion,
                               const T& load) {
  return CalcHertzContactRadiusFromLoad(reduced_modulus, radius,
                                        T(load + 2.0 * common::kPi * radius * work_of_adhesion));
}

/// DMT pull-off force F_c = −2πRW, N (negative: the tensile load at which the contact separates).
template <typename T>
T CalcDmtPullOffForce(const T& radius, const T& work_of_adhesion) {
  return -2.0 * common::kPi * radius * work_of_adhesion;
}

}  // namespace nanoteleop::contact
