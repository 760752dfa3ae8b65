#pragma once
/// Electrostatic force between a conducting tip and a grounded conducting sample held at a potential difference.
///
/// Equations (V = V_bias − V_cpd, d = gap, ε = ε0·εr) [docs/models.md §2.3; Hudlet et al., Eur. Phys. J. B 2, 5 (1998);
/// Smythe, Static and Dynamic Electricity §5.08; Jackson, Classical Electrodynamics §2.3]:
///   kSpherePlane (default; proximity limit d ≪ R):  F = −π·ε·R·V²/d,              ∂F/∂d = π·ε·R·V²/d²
///   kSpherePlaneHudlet (apex sphere, any d):        F = −π·ε·R²·V²/(d(d + R)),
///                                                   ∂F/∂d = π·ε·R²·V²(2d + R)/(d²(d + R)²)
///     (→ −π·ε·R·V²/d for d ≪ R and → −π·ε·R²V²/d² for d ≫ R)
///   kSpherePlaneExact (sphere of radius R at potential V over a grounded plane, any d; image-charge series):
///     C(d) = 4π·ε·R·sinh α · Σ_{n≥1} 1/sinh(nα),   cosh α = 1 + d/R,
///     F = ½V²·dC/dd = 2π·ε·V² · Σ_{n≥1} (coth α − n·coth nα)/sinh(nα),
///     ∂F/∂d = 2π·ε·V²/(R·sinh α) · Σ_{n≥1} d/dα[(coth α − n·coth nα)/sinh(nα)]
///     (the n = 1 term is zero; → −π·ε·R·V²/d·[1 − O((d/R)·ln(R/d))] for d ≪ R, → −π·ε·R²V²/d²·(1 − R/d) for
///     d ≫ R). The proximity law kSpherePlane overestimates it by +24 % at d = R/5.5, +98 % at d = 0.9R and
///     +368 % at d = 3.6R (10, 50 and 200 nm on a 55 nm tip); `kProximityValidGapPerRadius` = 1/5 is where the
///     proximity law's error reaches ≈ 26 % and a run is warned (CalcProximityElectrostaticWarning).
///     Numerics: sinh nα, cosh nα by the angle-addition recurrence (no allocation, no per-term transcendental);
///     the sum stops when the next term bounds the geometric tail (ratio ≤ e^{−α}(1 + α/40)) below 1e-16 of the
///     sum, at most kSpherePlaneSeriesMaxTerms terms, which suffices for d/R ≥ kMinExactGapPerRadius = 1e-7
///     (α ≥ 4.5e-4; ValidateOrThrow requires it at the cutoff a0, the smallest gap evaluated).
///   kParallelPlates (area A_p):                     F = −ε·A_p·V²/(2d²),          ∂F/∂d = ε·A_p·V²/d³
/// Sign convention: F < 0 (attractive) for any V ≠ 0 — the force depends on V² only.
/// Units: voltages V, εr dimensionless, R and d m, A_p m², F N, gradient N/m.
/// Validity: perfectly conducting tip apex and sample, uniform dielectric between them (εr, no ionic screening);
/// the cone and cantilever add a long-range term not included here. The proximity form overestimates the
/// sphere's force by the factor (d + R)/R to first order (5 % at d = 1 nm, R = 20 nm); use it for d < R/5 only.
/// Contact cutoff: the gap is clamped to ≥ a0 (`cutoff_distance`, 0.165 nm) exactly like the vdW force: for
/// d < a0 the force keeps its value at a0 and the gradient is 0 (avoids the 1/d singularity in contact).
/// Reference: Hudlet, Saint Jean, Guthmann & Berger, Eur. Phys. J. B 2, 5–10 (1998); Smythe (1968) §5.08;
/// docs/models.md §2.3, V20.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "common/force_gradient.h"
#include "common/physical_constants.h"

namespace nanoteleop::nanophysics {

enum class ElectrostaticGeometry {
  kSpherePlane,        ///< proximity limit −πεRV²/d (default; V20: 0.556 nN)
  kSpherePlaneHudlet,  ///< Hudlet's apex expression −πεR²V²/(d(d+R)) (0.530 nN at V20's point)
  kParallelPlates,     ///< −εA_pV²/(2d²)
  kSpherePlaneExact,   ///< the image-charge series of a sphere over a plane (any d/R)
};

/// "sphere_plane", "sphere_plane_hudlet", "parallel_plates", "sphere_plane_exact".
std::string_view ToString(ElectrostaticGeometry geometry);
/// Inverse of ToString; throws common::ValidationError listing the known names.
ElectrostaticGeometry ParseElectrostaticGeometry(std::string_view name);

/// Plain aggregate, SI. Defaults reproduce V20 (R = 20 nm, V = 1 V); docs/models.md §12 has no electrostatic default.
struct ElectrostaticParams {
  ElectrostaticGeometry geometry = ElectrostaticGeometry::kSpherePlane;
  double bias_voltage = 1.0;           ///< V_bias applied to the tip, V
  double contact_potential = 0.0;      ///< V_cpd (contact potential difference), V; typically 0.1–1 V
  double relative_permittivity = 1.0;  ///< εr of the gap medium (1 for air), ≥ 1
  double tip_radius = 20e-9;           ///< R, m (sphere geometries)
  double plate_area = 1e-12;           ///< A_p, m² (kParallelPlates)
  double cutoff_distance = common::kUniversalContactSeparation;  ///< a0, m: gap clamped to ≥ a0

  /// Throws common::ValidationError, struct name "electrostatic".
  void ValidateOrThrow() const;
};

/// Gap per tip radius above which the proximity law −πεRV²/d is outside its validity (d ≪ R): d > R/5.
inline constexpr double kProximityValidGapPerRadius = 0.2;
/// Bound on the terms of the kSpherePlaneExact series, and the smallest d/R at which it converges within them.
inline constexpr int kSpherePlaneSeriesMaxTerms = 100000;
inline constexpr double kMinExactGapPerRadius = 1e-7;

/// The once-per-run warning of a proximity law evaluated outside d ≪ R: a message when `params` is the kSpherePlane
/// law and `max_gap` (m, the largest gap the run evaluates it at) exceeds kProximityValidGapPerRadius·R, naming the
/// gap, R and the alternative models; std::nullopt otherwise (other geometries, or every gap within R/5).
std::optional<std::string> CalcProximityElectrostaticWarning(const ElectrostaticParams& params, double max_gap);

/// V = V_bias − V_cpd, V.
inline double CalcEffectiveVoltage(const ElectrostaticParams& params) {
  return params.bias_voltage - params.contact_potential;
}

/// Proximity sphere–plane −π·ε0·εr·R·V²/d (no clamping; d > 0).
template <typename T>
common::ForceGradient<T> CalcSpherePlaneElectrostatic(const T& relative_permittivity, const T& R, const T& V,
                                                      const T& d) {
  const T c = common::kPi * common::kVacuumPermittivity * relative_permittivity * R * V * V;
  return {-c / d, c / (d * d)};
}

/// Hudlet's apex expression −π·ε0·εr·R²·V²/(d(d + R)) (no clamping; d > 0).
template <typename T>
common::ForceGradient<T> CalcSpherePlaneHudletElectrostatic(const T& relative_permittivity, const T& R,
                                                            const T& V, const T& d) {
  const T c = common::kPi * common::kVacuumPermittivity * relative_permittivity * R * R * V * V;
  const T q = d * (d + R);
  return {-c / q, c * (2.0 * d + R) / (q * q)};
}

/// Exact sphere over a grounded plane, the image-charge series of the file comment (no clamping; d > 0,
/// d/R >= kMinExactGapPerRadius for full convergence). Never allocates or throws.
template <typename T>
common::ForceGradient<T> CalcSpherePlaneExactElectrostatic(const T& relative_permittivity, const T& R, const T& V,
                                                           const T& d) {
  using std::abs;
  using std::cosh;
  using std::log1p;
  using std::sinh;
  using std::sqrt;
  const T u = d / R;
  const T alpha = log1p(u + sqrt(u * (2.0 + u)));  // acosh(1 + d/R), accurate for small d/R
  const T sinh_a = sinh(alpha);
  const T cosh_a = cosh(alpha);
  const T coth_a = cosh_a / sinh_a;
  const T dcoth_a = -1.0 / (sinh_a * sinh_a);
  const T tail_factor = 1.0 + 2.0 / alpha;  // geometric tail ≤ term·r/(1 − r) with r ≤ e^{−α}(1 + α/40)
  T s_n = sinh_a;  // sinh(nα)
  T c_n = cosh_a;  // cosh(nα)
  T force_sum(0.0);
  T gradient_sum(0.0);
  for (int n = 1; n <= kSpherePlaneSeriesMaxTerms; ++n) {
    const double k = static_cast<double>(n);
    const T numerator = coth_a * s_n - k * c_n;  // (coth α − n coth nα)·sinh nα
    const T s2 = s_n * s_n;
    const T term = numerator / s2;
    const T dterm = (dcoth_a * s_n + coth_a * k * c_n - k * k * s_n) / s2 - 2.0 * k * c_n * numerator / (s2 * s_n);
    force_sum += term;
    gradient_sum += dterm;
    if (n >= 2 && abs(term) * tail_factor <= 1e-16 * abs(force_sum) &&
        abs(dterm) * tail_factor <= 1e-16 * abs(gradient_sum)) {
      break;
    }
    const T s_next = s_n * cosh_a + c_n * sinh_a;
    c_n = c_n * cosh_a + s_n * sinh_a;
    s_n = s_next;
  }
  const T c = 2.0 * common::kPi * common::kVacuumPermittivity * relative_permittivity * V * V;
  return {c * force_sum, c * gradient_sum / (R * sinh_a)};
}

/// Parallel plates −ε0·εr·A_p·V²/(2d²) (no clamping; d > 0).
template <typename T>
common::ForceGradient<T> CalcParallelPlateElectrostatic(const T& relative_permittivity, const T& area, const T& V,
                                                        const T& d) {
  const T c = common::kVacuumPermittivity * relative_permittivity * area * V * V;
  return {-c / (2.0 * d * d), c / (d * d * d)};
}

/// The force of `params.geometry` at `gap`, gap clamped to ≥ a0 (gradient 0 below). Never throws.
template <typename T>
common::ForceGradient<T> CalcElectrostaticForce(const ElectrostaticParams& params, const T& gap) {
  const bool clamped = gap < params.cutoff_distance;
  const T d = clamped ? T(params.cutoff_distance) : gap;
  const T eps_r(params.relative_permittivity);
  const T V(CalcEffectiveVoltage(params));
  common::ForceGradient<T> result;
  switch (params.geometry) {
    case ElectrostaticGeometry::kSpherePlane:
      result = CalcSpherePlaneElectrostatic<T>(eps_r, T(params.tip_radius), V, d);
      break;
    case ElectrostaticGeometry::kSpherePlaneHudlet:
      result = CalcSpherePlaneHudletElectrostatic<T>(eps_r, T(params.tip_radius), V, d);
      break;
    case ElectrostaticGeometry::kParallelPlates:
      result = CalcParallelPlateElectrostatic<T>(eps_r, T(params.plate_area), V, d);
      break;
    case ElectrostaticGeometry::kSpherePlaneExact:
      result = CalcSpherePlaneExactElectrostatic<T>(eps_r, T(params.tip_radius), V, d);
      break;
  }
  if (clamped) result.gradient = T(0.0);
  return result;
}

}  // namespace nanoteleop::nanophysics
