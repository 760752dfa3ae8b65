#pragma once
/// Force–indentation models fitted to AFM force curves (identification/fit_indentation.h).
///
/// Indentation δ (m, > 0 into the sample), force F (N, > 0 repulsive, docs/conventions.md). The indenter is
/// rigid; E (Pa) and ν are the sample's, and every model uses the rigid-indenter reduced modulus
///   E* = E/(1 − ν²).
/// Models (name in scenario/CLI files → formula):
///   hertz-paraboloid  F = (4/3)·E*·√R·δ^{3/2}                         [Hertz 1882; Johnson, Contact Mechanics §4.2]
///   hertz-cone        F = (2/π)·E*·tan α·δ²,  α = half-opening angle  [Sneddon, Int. J. Eng. Sci. 3, 47 (1965)]
///   hertz-pyramid4    F = 0.7453·E*·tan α·δ², α = face angle (face to axis), regular four-sided pyramid
///                                                                     [Bilodeau, J. Appl. Mech. 59, 519 (1992)]
///                     Two coefficients are quoted for Bilodeau's four-sided result: 0.7453 and 1/√2 = 0.7071
///                     (some AFM software). The boundary-element check below gives 0.741 (cells 0.1·δ·tan α; 0.738
///                     on finer cells): 0.5–1 % below 0.7453, as
///                     for the three-sided pyramid it is 0.7 % below 0.8887 — and 4 % above 1/√2. So 0.7453 is
///                     used (moduli 5 % below those of the 1/√2 form; multiply by 1.054 to compare with it).
///   hertz-pyramid     F = 0.8887·E*·tan θ·δ², θ = face angle, regular three-sided pyramid. The coefficient
///                     is the one attributed to Bilodeau (1992) in AFM analysis software (written 0.887 in some
///                     of it, so the primary source likely prints three digits). Independent check (not a copy
///                     of any published number): a boundary-element solution of the same idealised problem
///                     (rigid frictionless pyramid on a linear elastic half-space, Boussinesq kernel with exact
///                     integrals over square pressure cells, active-set iteration for p >= 0) at cell sizes
///                     0.05, 0.04 and 0.033 δ·tan θ gives 0.8835, 0.8824, 0.8826; the same code gives the cone's
///                     2/π to 0.03 %. So the coefficient is confirmed to 0.7 % (0.8887 is 0.7 % high, so E is
///                     0.7 % low against the exact elastic solution; 0.887 would be 0.5 % high); it is kept for
///                     agreement with other AFM software. A cone of the same cross-section area per depth gives
///                     only 0.819·tan θ: the equivalent-area cone is 7 % off for a triangle and is not a check.
///   sneddon-sphere    exact rigid sphere of radius R [Sneddon 1965]:
///                       δ = (a/2)·ln((R + a)/(R − a)) = R·u·atanh u,          u = a/R ∈ [0, 1)
///                       F = (E*/2)·[(a² + R²)·ln((R + a)/(R − a)) − 2aR] = E*R²·[(1 + u²)·atanh u − u]
///                     solved for u at a given δ by safeguarded Newton in double, then one Newton step in the
///                     scalar type so Jet derivatives follow the implicit-function theorem. For u < 0.1 the
///                     bracket is summed as Σ_{k>=1} 4k·u^{2k+1}/(4k² − 1) (no cancellation). → Hertz for a ≪ R.
///   dmt               F = (4/3)·E*·√R·δ^{3/2} − 2πRW for δ >= 0, 0 for δ < 0 (contact/hertz.h)
///   jkr               contact/jkr.h displacement-stable branch (exists down to δ_d < 0), W = work of adhesion
///   maugis-dugdale    contact/maugis_dugdale.h full Maugis (1992) solution with transition parameter λ;
///                     double only (the fit differentiates it numerically).
/// Units: R in m, α/θ in rad, W in J/m², λ dimensionless.
/// Validity: linear elastic, homogeneous half-space (no finite-thickness or bottom-effect correction), small
/// strain for the Hertz forms (δ ≪ R for the paraboloid), frictionless contact. Stated limits of the indentation
/// depth of the spherical-tip models (MaxValidIndentationOverRadius; `identify` warns beyond them):
///   hertz-paraboloid, dmt, jkr, maugis-dugdale   δ/R <= 0.1  (a = √(Rδ) <= 0.32 R): the paraboloid profile of a
///       spherical tip; there the Hertz force is 1.0 % above the exact sphere's (sneddon-sphere, same E*, R, δ),
///       and the difference grows ∝ δ/R (2.0 % at 0.2, 5.3 % at 0.5). For jkr and maugis-dugdale the contact
///       radius at a given δ is larger than Hertz's (the adhesive neck), so the same δ/R is a lower bound.
///   sneddon-sphere   δ/R <= 0.2747 (a/R <= 0.5, δ/R = u·atanh u at u = a/R): the spherical cap is exact, but
///       linear elasticity needs small strains and surface slopes: the surface slope at the contact edge is
///       a/√(R² − a²) = 0.58 (30°) and Tabor's representative strain 0.2·a/R = 10 % there (Johnson, Contact
///       Mechanics §6.2). Beyond δ = 2R (a = 0.96 R) the pipeline refuses the fit.
///   hertz-cone, hertz-pyramid, hertz-pyramid4   no depth limit in the model (it has no radius): the law needs
///       δ much larger than the apex rounding of the real tip, which the model does not know.

#include <cmath>
#include <optional>
#include <string_view>

#include "common/physical_constants.h"
#include "contact/contact_solution.h"
#include "contact/hertz.h"
#include "contact/jkr.h"

namespace nanoteleop::identification {

enum class IndentationModel {
  kHertzParaboloid,
  kHertzCone,
  kHertzPyramid,   ///< three-sided
  kHertzPyramid4,  ///< four-sided
  kSneddonSphere,
  kDmt,
  kJkr,
  kMaugisDugdale,
};

/// "hertz-paraboloid", "hertz-cone", "hertz-pyramid", "hertz-pyramid4", "sneddon-sphere", "dmt", "jkr",
/// "maugis-dugdale".
std::string_view ToString(IndentationModel model);
/// Inverse of ToString; throws common::ValidationError listing the names.
IndentationModel ParseIndentationModel(std::string_view name);
/// True for dmt, jkr, maugis-dugdale (they have a work of adhesion W).
bool HasWorkOfAdhesion(IndentationModel model);
/// True for the models whose force is ∝ δ² (cone and pyramids).
bool IsConical(IndentationModel model);

/// 0.8887, three-sided pyramid (checked to 0.7 % numerically, see the file comment).
inline constexpr double kThreeSidedPyramidCoefficient = 0.8887;
/// 0.7453, four-sided pyramid (Bilodeau 1992; checked to 1 % numerically, see the file comment).
inline constexpr double kFourSidedPyramidCoefficient = 0.7453;
/// 2/π, cone (Sneddon 1965).
inline constexpr double kConeCoefficient = 2.0 / common::kPi;

/// Indenter geometry (fixed during a fit).
struct IndenterGeometry {
  double tip_radius = 20e-9;  ///< R, m (> 0): paraboloid, sphere, DMT, JKR, Maugis–Dugdale.
  /// α (cone half-opening angle) or θ (pyramid face-to-axis angle), rad, in (0, π/2). Default 20°.
  double half_angle = 20.0 * common::kPi / 180.0;

  /// Messages read "indenter.tip_radius (-20 nm) must be > 0".
  void ValidateOrThrow() const;
};

/// The largest indentation over tip radius δ/R within the model's stated validity (file comment): 0.1 for the
/// paraboloid-profile models, 0.2747 for sneddon-sphere; std::nullopt for the cone and pyramids (no radius).
std::optional<double> MaxValidIndentationOverRadius(IndentationModel model);
/// One phrase naming the reason of that limit, for messages ("" for the models without one).
std::string_view IndentationValidityRule(IndentationModel model);

/// E* = E/(1 − ν²), Pa (rigid indenter).
template <typename T>
T CalcRigidIndenterReducedModulus(const T& youngs_modulus, double poisson_ratio) {
  return youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
}

/// Hertz paraboloid: (4/3)E*√R·δ^{3/2} for δ > 0, else 0. N.
template <typename T>
T CalcHertzParaboloidForce(const T& reduced_modulus, double radius, const T& indentation) {
  using std::sqrt;
  if (!(indentation > 0.0)) return T(0.0);
  return (4.0 / 3.0) * reduced_modulus * sqrt(radius * indentation) * indentation;
}

/// Power-law conical family: coefficient·E*·tan(angle)·δ² for δ > 0, else 0. N.
template <typename T>
T CalcConicalForce(double coefficient, const T& reduced_modulus, double half_angle, const T& indentation) {
  if (!(indentation > 0.0)) return T(0.0);
  return coefficient * std::tan(half_angle) * reduced_modulus * indentation * indentation;
}

namespace internal {
/// u = a/R solving u·atanh u = δ/R (δ/R >= 0), in double.
double SolveSneddonSphereRatio(double indentation_over_radius);
/// (1 + u²)·atanh u − u, with the series for u < 0.1.
template <typename T>
T SneddonSphereBracket(const T& u) {
  using std::log;
  if (u < 0.1) {
    const T u2 = u * u;
    T term = u * u2;  // u^{2k+1}, k = 1
    T sum(0.0);
    for (int k = 1; k <= 9; ++k) {
      sum += (4.0 * k / (4.0 * k * k - 1.0)) * term;
      term *= u2;
    }
    return sum;
  }
  return (1.0 + u * u) * (0.5 * log((1.0 + u) / (1.0 - u))) - u;
}
}  // namespace internal

/// Exact rigid sphere (Sneddon): F(δ) for δ > 0, else 0. N.
template <typename T>
T CalcSneddonSphereForce(const T& reduced_modulus, double radius, const T& indentation) {
  if (!(indentation > 0.0)) return T(0.0);
  const double u0 = internal::SolveSneddonSphereRatio(contact::internal::ScalarValue(indentation) / radius);
  const double atanh_u0 = std::atanh(u0);
  const double dh_du = atanh_u0 + u0 / (1.0 - u0 * u0);  // d(u·atanh u)/du
  // One Newton step in T: value unchanged, Jet part du = dδ/(R·h'(u0)).
  const T u = u0 + (indentation / radius - u0 * atanh_u0) / dh_du;
  return reduced_modulus * (radius * radius) * internal::SneddonSphereBracket(u);
}

/// Contact radius of the exact sphere, a = R·u(δ/R), m.
double CalcSneddonSphereContactRadius(double radius, double indentation);

/// Force of any model except maugis-dugdale (use CalcMaugisDugdaleIndentationForce). `work_of_adhesion` is
/// ignored by the non-adhesive models. N.
template <typename T>
T CalcIndentationForce(IndentationModel model, const IndenterGeometry& geometry, const T& reduced_modulus,
                       const T& work_of_adhesion, const T& indentation) {
  switch (model) {
    case IndentationModel::kHertzParaboloid:
      return CalcHertzParaboloidForce(reduced_modulus, geometry.tip_radius, indentation);
    case IndentationModel::kHertzCone:
      return CalcConicalForce(kConeCoefficient, reduced_modulus, geometry.half_angle, indentation);
    case IndentationModel::kHertzPyramid:
      return CalcConicalForce(kThreeSidedPyramidCoefficient, reduced_modulus, geometry.half_angle, indentation);
    case IndentationModel::kHertzPyramid4:
      return CalcConicalForce(kFourSidedPyramidCoefficient, reduced_modulus, geometry.half_angle, indentation);
    case IndentationModel::kSneddonSphere:
      return CalcSneddonSphereForce(reduced_modulus, geometry.tip_radius, indentation);
    case IndentationModel::kDmt: {
      const T radius(geometry.tip_radius);
      return contact::CalcDmtContact(reduced_modulus, radius, work_of_adhesion, indentation).force;
    }
    case IndentationModel::kJkr: {
      const T radius(geometry.tip_radius);
      return contact::CalcJkrContact(reduced_modulus, radius, work_of_adhesion, indentation).force;
    }
    case IndentationModel::kMaugisDugdale:
      break;
  }
  return T(0.0);
}

/// Maugis–Dugdale force on the displacement-stable branch with transition parameter λ (in [1e-3, 1e3]); 0
/// below the branch. The equilibrium separation passed to contact/ is z0 = 1.1570·(RW²/E*²)^{1/3}/λ. N.
double CalcMaugisDugdaleIndentationForce(double reduced_modulus, double radius, double work_of_adhesion,
                                         double maugis_parameter, double indentation);

}  // namespace nanoteleop::identification
