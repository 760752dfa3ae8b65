#pragma once
/// Non-retarded (and optionally Gregory-retarded) Hamaker van der Waals forces between a tip and a sample.
///
/// Equations (D = gap in m, A = Hamaker constant in J, R = radius in m) [docs/models.md §2.1]:
///   sphere–plane, Derjaguin (D ≪ R):  W = −AR/(6D)                              F = −AR/(6D²)
///   sphere–plane, exact Hamaker:      W = −(A/6)[R/D + R/(D+2R) + ln(D/(D+2R))]  F = −2AR³/(3D²(D+2R)²)
///   sphere R1 – sphere R2 (Derjaguin): W = −A·R1R2/(6D(R1+R2))                   F = −A·R1R2/(6D²(R1+R2))
///   plane–plane, per unit area:       W/area = −A/(12πD²)                       P = −A/(6πD³)  (Pa)
///   cylinder (R, length L) ∥ plane:   W = −A·L·√R/(12√2·D^{3/2})                F = −A·L·√R/(8√2·D^{5/2})
///   cone (half-angle θ) apex – plane: (energy diverges logarithmically)         F = −A·tan²θ/(6D)
///                                                                                  *(moderate confidence)*
///   Gregory retardation, sphere–plane: W = −(AR/(6D))·[1 + 14D/λ]⁻¹, λ ≈ 100 nm; with s = 14/λ,
///     F = −dW/dD = −(AR/6)·(1 + 2sD)/(D²(1 + sD)²),
///     dF/dD      = (AR/3)·[(1 + 2sD)² − sD(1 + sD)]/(D³(1 + sD)³).
///
/// Sign convention: F < 0 is attractive (pulls the tip toward the sample); with A > 0 every law here attracts.
/// A may be negative (A132 across a medium whose Hamaker constant lies between those of the bodies): the force
/// is then repulsive. Every force law returns common::ForceGradient{F in N, ∂F/∂D in N/m}.
///
/// Validity: continuum Lifshitz/Hamaker picture, D ≳ 0.2 nm. The Derjaguin forms need D ≪ R (they agree with
/// the exact sphere–plane form within 5 % for D ≤ 1 nm at R = 20 nm). The non-retarded forms hold for
/// D ≲ 5–10 nm; use `retarded` beyond that (sphere–plane and sphere–sphere only). The cone form is a
/// moderate-confidence literature result for a sharp cone far from its apex radius.
///
/// Contact cutoff (DMT-M saturation): the dispatcher CalcVanDerWaalsForce clamps the gap to D ≥ a0
/// (`cutoff_distance`, default D0 = 0.165 nm, Israelachvili's "universal" contact separation). For D < a0 the
/// force stays at its value at a0 and the gradient is 0, as in DMT-M/pyDAMPF/dForce; the energy continues
/// linearly so that F = −dW/dD holds everywhere.
///
/// References: Israelachvili, Intermolecular and Surface Forces, 3rd ed., ch. 13; Hamaker, Physica 4 (1937);
/// Gregory, J. Colloid Interface Sci. 83 (1981); docs/models.md §2.1 (SyFoS eq. 3, pyDAMPF attractive(), libgran
/// surface_hamaker_force.h for the exact sphere–plane form).

#include <cmath>
#include <limits>
#include <string_view>

#include "common/force_gradient.h"
#include "common/physical_constants.h"

namespace nanoteleop::nanophysics {

/// Which closed form CalcVanDerWaalsForce uses. Names in scenario files: see ToString().
enum class VanDerWaalsGeometry {
  kSpherePlane,       ///< Derjaguin sphere–plane, −AR/(6D²) (the DMT-M default)
  kSpherePlaneExact,  ///< Hamaker's exact sphere–plane, −2AR³/(3D²(D+2R)²)
  kSphereSphere,      ///< Derjaguin sphere–sphere, −A·R1R2/(6D²(R1+R2))
  kCylinderPlane,     ///< cylinder lying parallel to the plane, −A·L·√R/(8√2·D^{5/2})
  kConePlane,         ///< cone apex against the plane, −A·tan²θ/(6D) (moderate confidence)
};

/// "sphere_plane", "sphere_plane_exact", "sphere_sphere", "cylinder_plane", "cone_plane".
std::string_view ToString(VanDerWaalsGeometry geometry);
/// Inverse of ToString; throws common::ValidationError listing the known names.
VanDerWaalsGeometry ParseVanDerWaalsGeometry(std::string_view name);

/// Parameters of CalcVanDerWaalsForce. Plain aggregate, SI units; defaults are docs/models.md §12 (Si tip with native
/// oxide on SiO₂, R = 20 nm, A = 6.5e-20 J, a0 = 0.165 nm).
struct VanDerWaalsParams {
  VanDerWaalsGeometry geometry = VanDerWaalsGeometry::kSpherePlane;
  /// A (tip–sample, across the medium), J. May be negative (repulsive A132); must be finite.
  double hamaker_constant = 6.5e-20;
  /// R of the tip apex sphere (or of the cylinder), m.
  double tip_radius = 20e-9;
  /// R2 of the second sphere (particle) for kSphereSphere, m.
  double second_radius = 20e-9;
  /// L of the cylinder for kCylinderPlane, m.
  double cylinder_length = 100e-9;
  /// θ, half-angle of the cone for kConePlane, rad, in (0, π/2). Default 20° [R].
  double cone_half_angle = 20.0 * common::kPi / 180.0;
  /// a0, m: the gap is clamped to ≥ a0 (DMT-M saturation, gradient 0 below a0).
  double cutoff_distance = common::kUniversalContactSeparation;
  /// Apply Gregory's retardation factor (kSpherePlane and kSphereSphere only).
  bool retarded = false;
  /// λ of Gregory's factor, m (characteristic absorption wavelength, ≈ 100 nm).
  double retardation_wavelength = 100e-9;

  /// Throws common::ValidationError ("van_der_waals.<field> (<value>) must be <rule>"). Only the fields the
  /// selected geometry uses are checked (second_radius only for kSphereSphere, etc.).
  void ValidateOrThrow() const;
};

// ---------------------------------------------------------------------------------------------------------------
// Closed forms. Every argument is a T so that a fit can differentiate A and R as well as D; they are evaluated
// as written (no clamping): D must be > 0.

/// Sphere–plane, Derjaguin: F = −AR/(6D²), ∂F/∂D = AR/(3D³).
template <typename T>
common::ForceGradient<T> CalcSpherePlaneVanDerWaals(const T& A, const T& R, const T& D) {
  const T AR = A * R;
  return {-AR / (6.0 * D * D), AR / (3.0 * D * D * D)};
}
/// W = −AR/(6D), J.
template <typename T>
T CalcSpherePlaneVanDerWaalsEnergy(const T& A, const T& R, const T& D) {
  return -A * R / (6.0 * D);
}

/// Sphere–plane, exact: F = −2AR³/(3D²(D+2R)²), ∂F/∂D = (8AR³/3)(D+R)/(D³(D+2R)³).
template <typename T>
common::ForceGradient<T> CalcSpherePlaneExactVanDerWaals(const T& A, const T& R, const T& D) {
  const T R3 = R * R * R;
  const T S = D + 2.0 * R;
  const T DS = D * S;
  return {-2.0 * A * R3 / (3.0 * DS * DS), 8.0 * A * R3 * (D + R) / (3.0 * DS * DS * DS)};
}
/// W = −(A/6)[R/D + R/(D+2R) + ln(D/(D+2R))], J. Loses relative precision by cancellation for D ≫ R.
template <typename T>
T CalcSpherePlaneExactVanDerWaalsEnergy(const T& A, const T& R, const T& D) {
  using std::log;
  const T S = D + 2.0 * R;
  return -(A / 6.0) * (R / D + R / S + log(D / S));
}

/// Sphere–sphere, Derjaguin: the sphere–plane law with R = R1R2/(R1+R2).
template <typename T>
common::ForceGradient<T> CalcSphereSphereVanDerWaals(const T& A, const T& R1, const T& R2, const T& D) {
  return CalcSpherePlaneVanDerWaals<T>(A, R1 * R2 / (R1 + R2), D);
}
template <typename T>
T CalcSphereSphereVanDerWaalsEnergy(const T& A, const T& R1, const T& R2, const T& D) {
  return CalcSpherePlaneVanDerWaalsEnergy<T>(A, R1 * R2 / (R1 + R2), D);
}

/// Plane–plane, per unit area: `force` is the pressure P = −A/(6πD³) in Pa, `gradient` ∂P/∂D = A/(2πD⁴) in Pa/m.
template <typename T>
common::ForceGradient<T> CalcPlanePlaneVanDerWaalsPressure(const T& A, const T& D) {
  const T D3 = D * D * D;
  return {-A / (6.0 * common::kPi * D3), A / (2.0 * common::kPi * D3 * D)};
}
/// W/area = −A/(12πD²), J/m².
template <typename T>
T CalcPlanePlaneVanDerWaalsEnergyPerArea(const T& A, const T& D) {
  return -A / (12.0 * common::kPi * D * D);
}

/// Cylinder (radius R, length L) parallel to a plane: F = −A·L·√R/(8√2·D^{5/2}), ∂F/∂D = (5/2)|F|/D.
template <typename T>
common::ForceGradient<T> CalcCylinderPlaneVanDerWaals(const T& A, const T& R, const T& L, const T& D) {
  using std::sqrt;
  const T D52 = D * D * sqrt(D);
  const T F = -A * L * sqrt(R) / (8.0 * std::sqrt(2.0) * D52);
  return {F, -2.5 * F / D};
}
/// W = −A·L·√R/(12√2·D^{3/2}), J.
template <typename T>
T CalcCylinderPlaneVanDerWaalsEnergy(const T& A, const T& R, const T& L, const T& D) {
  using std::sqrt;
  return -A * L * sqrt(R) / (12.0 * std::sqrt(2.0) * D * sqrt(D));
}

/// Cone (half-angle θ) apex against a plane: F = −A·tan²θ/(6D), ∂F/∂D = A·tan²θ/(6D²). Moderate confidence.
template <typename T>
common::ForceGradient<T> CalcConePlaneVanDerWaals(const T& A, const T& half_angle, const T& D) {
  using std::tan;
  const T t = tan(half_angle);
  const T F = -A * t * t / (6.0 * D);
  return {F, -F / D};
}

/// Gregory-retarded sphere–plane (λ = wavelength in m): see the header comment for F and ∂F/∂D.
template <typename T>
common::ForceGradient<T> CalcRetardedSpherePlaneVanDerWaals(const T& A, const T& R, const T& wavelength,
                                                            const T& D) {
  const T s = 14.0 / wavelength;
  const T u = 1.0 + s * D;             // 1 + sD
  const T up = 1.0 + 2.0 * s * D;      // d(D·u)/dD
  const T q = D * u;                   // D(1 + sD)
  const T AR = A * R;
  return {-(AR / 6.0) * up / (q * q), (AR / 3.0) * (up * up - s * q) / (q * q * q)};
}
/// W = −(AR/(6D))/(1 + 14D/λ), J.
template <typename T>
T CalcRetardedSpherePlaneVanDerWaalsEnergy(const T& A, const T& R, const T& wavelength, const T& D) {
  return -(A * R / (6.0 * D)) / (1.0 + 14.0 * D / wavelength);
}

// ---------------------------------------------------------------------------------------------------------------
// Dispatcher.

/// The force of `params.geometry` at `gap`, with the gap clamped to ≥ a0 (gradient 0 below a0).
/// Never throws; `params` must have passed ValidateOrThrow().
/// R for the sphere laws, m: the tip radius against a plane, R1R2/(R1+R2) for kSphereSphere (Derjaguin).
inline double CalcEffectiveSphereRadius(const VanDerWaalsParams& params) {
  return params.geometry == VanDerWaalsGeometry::kSphereSphere
             ? params.tip_radius * params.second_radius / (params.tip_radius + params.second_radius)
             : params.tip_radius;
}

template <typename T>
common::ForceGradient<T> CalcVanDerWaalsForce(const VanDerWaalsParams& params, const T& gap) {
  const bool clamped = gap < params.cutoff_distance;
  const T D = clamped ? T(params.cutoff_distance) : gap;
  const T A(params.hamaker_constant);
  const T R(params.tip_radius);
  common::ForceGradient<T> result;
  switch (params.geometry) {
    case VanDerWaalsGeometry::kSpherePlane:
    case VanDerWaalsGeometry::kSphereSphere: {
      const T R_eff(CalcEffectiveSphereRadius(params));
      result = params.retarded
                   ? CalcRetardedSpherePlaneVanDerWaals<T>(A, R_eff, T(params.retardation_wavelength), D)
                   : CalcSpherePlaneVanDerWaals<T>(A, R_eff, D);
      break;
    }
    case VanDerWaalsGeometry::kSpherePlaneExact:
      result = CalcSpherePlaneExactVanDerWaals<T>(A, R, D);
      break;
    case VanDerWaalsGeometry::kCylinderPlane:
      result = CalcCylinderPlaneVanDerWaals<T>(A, R, T(params.cylinder_length), D);
      break;
    case VanDerWaalsGeometry::kConePlane:
      result = CalcConePlaneVanDerWaals<T>(A, T(params.cone_half_angle), D);
      break;
  }
  if (clamped) result.gradient = T(0.0);
  return result;
}

/// True when CalcVanDerWaalsEnergy is defined for the geometry (every geometry except kConePlane).
constexpr bool HasVanDerWaalsEnergy(VanDerWaalsGeometry geometry) {
  return geometry != VanDerWaalsGeometry::kConePlane;
}

/// The interaction energy W(gap), J, consistent with CalcVanDerWaalsForce: for gap < a0 it continues linearly,
/// W(a0) − F(a0)·(gap − a0), so F = −dW/dgap everywhere. Returns NaN for kConePlane (no finite energy).
template <typename T>
T CalcVanDerWaalsEnergy(const VanDerWaalsParams& params, const T& gap) {
  const bool clamped = gap < params.cutoff_distance;
  const T D = clamped ? T(params.cutoff_distance) : gap;
  const T A(params.hamaker_constant);
  const T R(params.tip_radius);
  T energy(0.0);
  switch (params.geometry) {
    case VanDerWaalsGeometry::kSpherePlane:
    case VanDerWaalsGeometry::kSphereSphere: {
      const T R_eff(CalcEffectiveSphereRadius(params));
      energy = params.retarded
                   ? CalcRetardedSpherePlaneVanDerWaalsEnergy<T>(A, R_eff, T(params.retardation_wavelength), D)
                   : CalcSpherePlaneVanDerWaalsEnergy<T>(A, R_eff, D);
      break;
    }
    case VanDerWaalsGeometry::kSpherePlaneExact:
      energy = CalcSpherePlaneExactVanDerWaalsEnergy<T>(A, R, D);
      break;
    case VanDerWaalsGeometry::kCylinderPlane:
      energy = CalcCylinderPlaneVanDerWaalsEnergy<T>(A, R, T(params.cylinder_length), D);
      break;
    case VanDerWaalsGeometry::kConePlane:
      return T(std::numeric_limits<double>::quiet_NaN());
  }
  if (clamped) energy -= CalcVanDerWaalsForce<T>(params, D).force * (gap - D);
  return energy;
}

}  // namespace nanoteleop::nanophysics
