#pragma once
/// Effective (composite) elastic and geometric quantities of a contact between two bodies.
///
/// Equations [docs/models.md §3; K. L. Johnson, Contact Mechanics (CUP 1985) §4.2 and §7.1]:
///   1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2      reduced (contact) modulus E*, Pa
///   G    = E/(2(1 + ν))                     shear modulus of one body, Pa
///   1/G* = (2 − ν1)/G1 + (2 − ν2)/G2        effective shear modulus of tangential (lateral) stiffness, Pa
///                                           [Carpick et al.; Lantz et al. PRB 55, 10776 (1997)]
///   1/R  = 1/R1 + 1/R2                      effective radius R, m: sphere–sphere (tip on particle, particle on
///                                           particle). A plane is the sentinel radius `kPlane` (= +∞), so
///                                           R = R1 for a sphere on a flat.
///   K    = (4/3)E*                          the "K" of JKR and Maugis, Pa
///   W    = γ1 + γ2 − γ12                    work of adhesion, J/m² (= 2γ for identical surfaces)
/// Units: SI throughout (Pa, m, J/m²). Validity: linear elastic, isotropic bodies, small strain (a ≪ R),
/// ν in (−1, 0.5]; only convex–convex or convex–flat pairs (both radii > 0).

#include <limits>
#include <string_view>

#include "common/physical_constants.h"

namespace nanoteleop::contact {

/// Radius of a flat surface (+∞). Use it as `radius2` of a sphere-on-flat contact.
inline constexpr double kPlane = std::numeric_limits<double>::infinity();

/// Isotropic linear-elastic material.
struct ElasticMaterial {
  double youngs_modulus = 169e9;  ///< E, Pa (> 0; default Si).
  double poisson_ratio = 0.22;    ///< ν, dimensionless, in (−1, 0.5].

  /// Messages read "material.youngs_modulus (-1 GPa) must be > 0".
  void ValidateOrThrow() const { ValidateOrThrow("material"); }
  /// The same checks under another struct name (e.g. "contact_pair.body1").
  void ValidateOrThrow(std::string_view struct_name) const;
};

/// Geometry, materials and surface energy of one two-body contact (tip–sample, tip–particle,
/// particle–substrate). Reduced to the effective quantities by MakeContactParams (contact/contact_model.h).
struct ContactPair {
  ElasticMaterial body1{};           ///< First body (usually the tip), default Si 169 GPa, ν 0.22.
  double radius1 = 20e-9;            ///< R1, m (> 0; kPlane allowed if radius2 is finite).
  ElasticMaterial body2{72e9, 0.17}; ///< Second body (sample or particle), default fused SiO₂.
  double radius2 = kPlane;           ///< R2, m (> 0 or kPlane).
  double work_of_adhesion = 0.0633;  ///< W, J/m² (>= 0). Default matches the DMT-M pull-off of V3.
  /// z0, m (> 0): equilibrium separation of the Lennard-Jones surface potential, used only for the
  /// Tabor/Maugis parameter (typical 0.2–0.3 nm).
  double equilibrium_separation = 0.3e-9;

  /// Messages read "contact_pair.radius1 (-20 nm) must be > 0".
  void ValidateOrThrow() const;
};

/// Shear modulus G = E/(2(1 + ν)), Pa.
template <typename T>
T CalcShearModulus(const T& youngs_modulus, const T& poisson_ratio) {
  return youngs_modulus / (2.0 * (1.0 + poisson_ratio));
}

/// Reduced modulus E*, Pa: 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2.
template <typename T>
T CalcReducedModulus(const T& e1, const T& nu1, const T& e2, const T& nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

/// Effective shear modulus G*, Pa: 1/G* = (2 − ν1)/G1 + (2 − ν2)/G2.
template <typename T>
T CalcEffectiveShearModulus(const T& e1, const T& nu1, const T& e2, const T& nu2) {
  return 1.0 / ((2.0 - nu1) / CalcShearModulus(e1, nu1) + (2.0 - nu2) / CalcShearModulus(e2, nu2));
}

double CalcReducedModulus(const ElasticMaterial& body1, const ElasticMaterial& body2);
double CalcEffectiveShearModulus(const ElasticMaterial& body1, const ElasticMaterial& body2);

/// Effective radius R = R1R2/(R1 + R2), m. Either radius may be kPlane (then R is the other radius);
/// both kPlane (flat on flat) gives kPlane, which no force law accepts.
double CalcEffectiveRadius(double radius1, double radius2);

/// K = (4/3)E*, Pa.
template <typename T>
T CalcJkrStiffnessModulus(const T& reduced_modulus) {
  return (4.0 / 3.0) * reduced_modulus;
}

}  // namespace nanoteleop::contact
