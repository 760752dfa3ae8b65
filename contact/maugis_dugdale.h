#pragma once
/// Maugis–Dugdale adhesive contact, the Tabor/Maugis transition parameter and the Carpick–Ogletree–Salmeron
/// (COS) approximations.
///
/// Transition parameters [Tabor, JCIS 58, 2 (1977); Maugis, JCIS 150, 243 (1992); Johnson & Greenwood,
/// JCIS 192, 326 (1997); docs/models.md §3]:
///   Tabor  μ = (R·W²/(E*²·z0³))^{1/3}
///   Maugis λ = 2σ0·(R/(πWK²))^{1/3},  K = (4/3)E*.
///   The Dugdale stress σ0 is matched to the maximum stress of the Lennard-Jones surface law,
///   σ0 = 16W/(9√3·z0) (range h0 = W/σ0 = 0.974·z0), which makes λ = kMaugisPerTabor·μ with
///   kMaugisPerTabor = 2·(16/(9√3))·(9/(16π))^{1/3} = 1.1570.
///   Regime (Johnson–Greenwood map): DMT for λ < 0.1, JKR for λ > 5, Maugis–Dugdale in between.
///
/// Full Maugis (1992) solution, dimensionless with Ā = a(K/(πWR²))^{1/3}, F̄ = F/(πWR),
/// δ̄ = δ/(π²W²R/K²)^{1/3}, m = c/a (c = outer radius of the Dugdale zone):
///   F̄ = Ā³ − λĀ²(√(m²−1) + m²·arctan√(m²−1))
///   δ̄ = Ā² − (4/3)λĀ√(m²−1)
///   1 = (λĀ²/2)[√(m²−1) + (m²−2)·arctan√(m²−1)] + (4λ²Ā/3)[√(m²−1)·arctan√(m²−1) − m + 1]
/// The third equation fixes m(Ā). Its right side increases strictly in both Ā and m (>= 1), so m(Ā) is unique.
/// Internally the solution is parametrised by s = √(m²−1) ∈ (0, ∞), for which the third equation is a
/// quadratic in Ā (solved in closed form); s → 0 is Ā → ∞ and s → ∞ is Ā → 0.
/// Limits: λ → 0 gives DMT (pull-off F̄ = −2), λ → ∞ gives JKR (F̄ = Ā³ − √(6Ā³), δ̄ = Ā² − (2/3)√(6Ā),
/// pull-off −3/2).
/// Branches: the load-control branch is Ā >= Ā(F̄ minimum); the displacement-control (stable) branch is
/// Ā >= Ā(δ̄ minimum). For λ below ≈ 0.94 the δ̄ minimum is at Ā → 0, where δ̄ → −(4/3)λc̄0 and
/// F̄ → −(π/2)λc̄0² with (πλ/4)c̄0² + (4λ²/3)(π/2 − 1)c̄0 = 1. This model does not continue the solution past a = 0
/// (the non-contacting Dugdale regime); below the branch the dimensional law returns `in_contact = false`.
/// Numerics: double only. Each call solves from scratch (no cached state): ~100 evaluations of atan/sqrt.
/// Validity of the implementation: 1e-3 <= λ <= 1e3 (outside, use DMT or JKR; ContactParams enforces it).
///
/// COS approximations [Carpick, Ogletree & Salmeron, JCIS 211, 395 (1999); docs/models.md §3]:
///   α from λ = −0.924·ln(1 − 1.02α)  (α = 0 DMT, α → 0.98 JKR)
///   pull-off coefficient χ(λ) = −F_c/(πWR) = 7/4 − (1/4)(4.04λ^{1/4} − 1)/(4.04λ^{1/4} + 1)  (2 at λ = 0, 1.5 at ∞)
///   a(F) = a0·[(α + √(1 − F/F_c))/(1 + α)]^{2/3}, a0 = zero-load radius, F_c < 0 the pull-off force.
/// Finding of the tests (maugis_dugdale_test.cc): the χ(λ) formula as printed here agrees with the minimum of
/// the full Maugis F̄ only near λ ≈ 1 (0.1 % at λ = 1); it is 15 % low at λ = 0.1 (1.653 vs 1.951) and 4 % high at
/// λ = 3 (1.579 vs 1.517). Its λ^{1/4} approach to both limits is far slower than Maugis'. Predictive code here
/// therefore takes F_c and a0 from the full solution; the χ(λ) formula is kept for comparison (docs/models.md §3).

#include <optional>
#include <string_view>

#include "contact/contact_solution.h"

namespace nanoteleop::contact {

/// λ/μ = 2·(16/(9√3))·(9/(16π))^{1/3} ≈ 1.1570 (Dugdale stress matched to the Lennard-Jones maximum stress).
double MaugisPerTaborFactor();

/// Tabor parameter μ = (R·W²/(E*²·z0³))^{1/3}, dimensionless. E* (Pa), R (m), W (J/m²), z0 (m).
double CalcTaborParameter(double reduced_modulus, double radius, double work_of_adhesion,
                          double equilibrium_separation);
/// Maugis parameter λ = 1.1570·μ, dimensionless.
double CalcMaugisParameter(double reduced_modulus, double radius, double work_of_adhesion,
                           double equilibrium_separation);

/// Recommended adhesion model (Johnson–Greenwood map): DMT for λ < 0.1, JKR for λ > 5, else Maugis–Dugdale.
enum class AdhesionRegime { kDmt, kMaugisDugdale, kJkr };
AdhesionRegime ClassifyAdhesionRegime(double maugis_parameter);
/// "DMT", "Maugis-Dugdale", "JKR".
std::string_view AdhesionRegimeName(AdhesionRegime regime) noexcept;

/// COS transition parameter α(λ) = (1 − exp(−λ/0.924))/1.02, the inverse of λ = −0.924·ln(1 − 1.02α).
double CalcCosAlpha(double maugis_parameter);
/// λ(α) = −0.924·ln(1 − 1.02α), α in [0, 1/1.02).
double CalcCosMaugisParameter(double alpha);
/// χ(λ) = −F_c/(πWR) from the COS fit (positive; 2 at λ = 0, 1.5 at λ → ∞).
double CalcCosPullOffCoefficient(double maugis_parameter);
/// COS contact radius a = a0·[(α + √(1 − F/F_c))/(1 + α)]^{2/3}, m; a0 (m) zero-load radius, F_c (N, < 0)
/// pull-off force, F (N) load. Returns 0 for F < F_c (no contact).
double CalcCosContactRadius(double zero_load_radius, double alpha, double pull_off_force, double load);

/// One point of the dimensionless Maugis solution.
struct MaugisDugdalePoint {
  double radius = 0.0;       ///< Ā, contact radius.
  double zone_ratio = 1.0;   ///< m = c/a (>= 1; +∞ at Ā = 0).
  double load = 0.0;         ///< F̄.
  double indentation = 0.0;  ///< δ̄.
  double dload_dradius = 0.0;        ///< dF̄/dĀ along the solution.
  double dindentation_dradius = 0.0; ///< dδ̄/dĀ along the solution.
  double dload_dindentation = 0.0;   ///< dF̄/dδ̄ along the solution (the dimensionless normal stiffness).
};

/// Solves the third equation for m at a given Ā > 0 (bracketing + safeguarded Newton in s = √(m²−1)).
MaugisDugdalePoint SolveMaugisDugdaleAtRadius(double maugis_parameter, double radius);
/// Point on the displacement-stable branch with δ̄ = `indentation`; nullopt below the branch minimum.
std::optional<MaugisDugdalePoint> SolveMaugisDugdaleAtIndentation(double maugis_parameter, double indentation);
/// Point on the load-stable branch with F̄ = `load`; nullopt below the (load-control) pull-off.
std::optional<MaugisDugdalePoint> SolveMaugisDugdaleAtLoad(double maugis_parameter, double load);

struct MaugisDugdaleCriticalPoints {
  MaugisDugdalePoint load_pull_off;         ///< Minimum of F̄ (pull-off under load control).
  MaugisDugdalePoint indentation_minimum;   ///< Minimum of δ̄ (end of the displacement-stable branch).
  bool indentation_minimum_at_zero_radius = false;  ///< True when that minimum is the Ā → 0 limit.
  MaugisDugdalePoint zero_load;             ///< F̄ = 0 on the load-stable branch.
};
MaugisDugdaleCriticalPoints CalcMaugisDugdaleCriticalPoints(double maugis_parameter);

/// Scales that make the Maugis quantities dimensionless: a = radius·Ā, F = force·F̄, δ = indentation·δ̄.
struct MaugisDugdaleScales {
  double radius = 0.0;       ///< (πWR²/K)^{1/3}, m
  double force = 0.0;        ///< πWR, N
  double indentation = 0.0;  ///< (π²W²R/K²)^{1/3}, m
};
MaugisDugdaleScales CalcMaugisDugdaleScales(double reduced_modulus, double radius, double work_of_adhesion);

/// Dimensional Maugis–Dugdale contact at indentation δ (m) on the displacement-stable branch.
/// Requires W > 0 and λ in [1e-3, 1e3]. `stiffness` = dF/dδ (N/m).
ContactSolution<double> CalcMaugisDugdaleContact(double reduced_modulus, double radius, double work_of_adhesion,
                                                 double equilibrium_separation, double indentation);
/// Load-control pull-off force from the full solution, N (negative).
double CalcMaugisDugdalePullOffForce(double reduced_modulus, double radius, double work_of_adhesion,
                                     double equilibrium_separation);
/// Lowest indentation of the displacement-stable branch, m (negative).
double CalcMaugisDugdaleMinimumIndentation(double reduced_modulus, double radius, double work_of_adhesion,
                                           double equilibrium_separation);
/// Contact radius on the load-stable branch under load F, m; 0 below pull-off.
double CalcMaugisDugdaleContactRadiusFromLoad(double reduced_modulus, double radius, double work_of_adhesion,
                                              double equilibrium_separation, double load);

}  // namespace nanoteleop::contact
