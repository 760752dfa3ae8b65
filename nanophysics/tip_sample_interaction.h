#pragma once
/// Short-range tip–sample laws and the composite tip–sample interaction used by the cantilever models.
///
/// Equations (d = gap, a0 = contact distance, R = tip radius, A = Hamaker constant, E* = reduced modulus)
/// [docs/models.md §2.4, §3, §8]:
///   DMT-M (VEDA/dForce/pyDAMPF):  d ≥ a0:  F = −AR/(6d²),                          ∂F/∂d = AR/(3d³)
///                                 d < a0:  F = −AR/(6a0²) + (4/3)E*√R·(a0 − d)^{3/2}, ∂F/∂d = −2E*√R·√(a0 − d)
///     pull-off (adhesion maximum) AR/(6a0²) = 2πRW with W = A/(12π·a0²) — DMT's pull-off exactly (V3).
///   Lennard-Jones sphere–plane:   F = −AR/(6d²) + AR·σ⁶/(180·d⁸),  equilibrium d_e = σ/30^{1/6}
///     (repulsive part ∂/∂d = −2ARσ⁶/(45·d⁹)); the repulsion saturates below d = σ/10 (gradient 0) so that
///     d ≤ 0 stays finite.
///   Double layer (liquid, pyDAMPF dlvoe): F = (4πR/(εr·ε0))·σ_t·σ_s·λ_D·exp(−d/λ_D), ∂F/∂d = −F/λ_D
///     (repulsive for like charges); gap clamped to ≥ a0 like vdW.
///     Debye length of a 1:1 electrolyte: λ_D = √(εr·ε0·k_B·T/(2·N_A·e²·I)); at 25 °C in water
///     λ_D = 0.304 nm/√(I[mol/L]).
///   Viscous contact term (pyDAMPF viscoel): F = −η·√(R(a0 − d))·ḋ for d < a0, 0 otherwise; ḋ = gap rate. It
///     opposes the motion (ḋ < 0, pressing in, gives F > 0). ∂F/∂d = η·√R·ḋ/(2√(a0 − d)) (unbounded as d → a0⁻;
///     the force itself is continuous), damping coefficient c = −∂F/∂ḋ = η·√(R(a0 − d)).
///
/// Composite [docs/models.md §2.4, "Recommended composite"]: F_ts = F_vdW (clamped at a0) + F_repulsion (DMT-M Hertz
/// term or LJ σ⁶ term) + F_cap (hysteretic, neck state passed in) + F_el + F_DL + F_visc, each reported separately
/// in InteractionForces. With kDmtM the vdW part saturating at a0 and the Hertz term together are exactly the
/// DMT-M law above.
///
/// Sign convention: F < 0 attractive, F > 0 repulsive; gradient = ∂F/∂gap in N/m.
/// Units: A J, R/a0/d/σ/λ_D m, E* Pa, σ_t/σ_s C/m², η Pa·s, ḋ m/s, I mol/m³ (SI; 1 mol/L = 1000 mol/m³), F N.
/// Validity: DMT-M is the standard for stiff, weakly adhesive contacts (Tabor λ < 0.1–0.3: Si, Au, mica); use
/// a COS/JKR contact model (contact/) for polymers. The LJ form is a smooth alternative with the same far field.
/// References: pyDAMPF (pyF4all/pyDAMPF, `attractive`, `repulsive`, `lej`, `dlvoe`, `viscoel`); Maugis,
/// Contact, Adhesion and Rupture of Elastic Solids (2000); Israelachvili ch. 14 (Debye length); docs/models.md §2.4.

#include <cmath>
#include <optional>
#include <string_view>

#include "common/force_gradient.h"
#include "common/physical_constants.h"
#include "nanophysics/capillary.h"
#include "nanophysics/electrostatic.h"
#include "nanophysics/van_der_waals.h"

namespace nanoteleop::nanophysics {

// ---------------------------------------------------------------------------------------------------------------
// Individual laws (all arguments T so that fits can differentiate parameters too).

/// The full DMT-M law (attraction saturating at a0 plus the Hertz term below a0).
template <typename T>
common::ForceGradient<T> CalcDmtMForce(const T& A, const T& R, const T& reduced_modulus, const T& a0,
                                       const T& gap) {
  using std::sqrt;
  if (gap >= a0) return CalcSpherePlaneVanDerWaals<T>(A, R, gap);
  const T indentation = a0 - gap;
  const T root = sqrt(indentation);
  const T stiffness = reduced_modulus * sqrt(R);
  return {-A * R / (6.0 * a0 * a0) + (4.0 / 3.0) * stiffness * indentation * root, -2.0 * stiffness * root};
}

/// The repulsive (Hertz) part of DMT-M alone: (4/3)E*√R(a0 − d)^{3/2} for d < a0, else 0.
template <typename T>
common::ForceGradient<T> CalcDmtMRepulsion(const T& R, const T& reduced_modulus, const T& a0, const T& gap) {
  using std::sqrt;
  if (gap >= a0) return {T(0.0), T(0.0)};
  const T indentation = a0 - gap;
  const T root = sqrt(indentation);
  const T stiffness = reduced_modulus * sqrt(R);
  return {(4.0 / 3.0) * stiffness * indentation * root, -2.0 * stiffness * root};
}

/// DMT pull-off force AR/(6a0²), N (magnitude; = 2πRW with W = A/(12πa0²)).
double CalcDmtPullOffForce(double hamaker_constant, double tip_radius, double contact_distance);

/// The repulsive part of the LJ sphere–plane law, ARσ⁶/(180d⁸), saturated below d = σ/10.
template <typename T>
common::ForceGradient<T> CalcLennardJonesRepulsion(const T& A, const T& R, const T& sigma, const T& gap) {
  const bool saturated = gap < 0.1 * sigma;
  const T d = saturated ? T(0.1 * sigma) : gap;
  const T s2 = sigma * sigma;
  const T s6 = s2 * s2 * s2;
  const T d2 = d * d;
  const T d4 = d2 * d2;
  const T d8 = d4 * d4;
  const T force = A * R * s6 / (180.0 * d8);
  return {force, saturated ? T(0.0) : -8.0 * force / d};
}

/// The full LJ sphere–plane law −AR/(6d²) + ARσ⁶/(180d⁸) (d > σ/10).
template <typename T>
common::ForceGradient<T> CalcLennardJonesForce(const T& A, const T& R, const T& sigma, const T& gap) {
  return CalcSpherePlaneVanDerWaals<T>(A, R, gap) + CalcLennardJonesRepulsion<T>(A, R, sigma, gap);
}

/// d_e = σ/30^{1/6}, m: the gap where the LJ sphere–plane force vanishes.
double CalcLennardJonesEquilibriumGap(double sigma);

/// Double-layer force (4πR/(εr·ε0))·σ_t·σ_s·λ_D·exp(−d/λ_D) (no clamping).
template <typename T>
common::ForceGradient<T> CalcDoubleLayerForce(const T& R, const T& tip_charge_density,
                                              const T& sample_charge_density, const T& debye_length,
                                              const T& relative_permittivity, const T& gap) {
  using std::exp;
  const T force = 4.0 * common::kPi * R / (relative_permittivity * common::kVacuumPermittivity) *
                  tip_charge_density * sample_charge_density * debye_length * exp(-gap / debye_length);
  return {force, -force / debye_length};
}

/// λ_D = √(εr·ε0·k_B·T/(2·N_A·e²·I)), m, for a 1:1 electrolyte of ionic strength I in mol/m³.
double CalcDebyeLength(double ionic_strength, double relative_permittivity, double temperature);
/// λ_D = 0.304 nm/√(I[mol/L]) (water, 25 °C); `ionic_strength` in mol/m³ (1 mM = 1 mol/m³).
double CalcDebyeLengthWater25C(double ionic_strength);

/// Viscous contact force −η·√(R(a0 − d))·ḋ for d < a0, else 0; gradient = ∂F/∂d at fixed ḋ.
template <typename T>
common::ForceGradient<T> CalcViscousContactForce(const T& viscosity, const T& R, const T& a0, const T& gap,
                                                 const T& gap_rate) {
  using std::sqrt;
  if (gap >= a0) return {T(0.0), T(0.0)};
  const T root = sqrt(R * (a0 - gap));
  return {-viscosity * root * gap_rate, viscosity * R * gap_rate / (2.0 * root)};
}

/// Damping coefficient c = η·√(R(a0 − d)), N·s/m (F_visc = −c·ḋ), 0 for d ≥ a0.
template <typename T>
T CalcViscousContactDamping(const T& viscosity, const T& R, const T& a0, const T& gap) {
  using std::sqrt;
  if (gap >= a0) return T(0.0);
  return viscosity * sqrt(R * (a0 - gap));
}

// ---------------------------------------------------------------------------------------------------------------
// Composite.

enum class ShortRangeModel {
  kNone,          ///< vdW (clamped at a0) only: no repulsive wall
  kDmtM,          ///< Hertz term (4/3)E*√R(a0 − d)^{3/2} below a0 (default)
  kLennardJones,  ///< ARσ⁶/(180d⁸)
};

/// "none", "dmt_m", "lennard_jones".
std::string_view ToString(ShortRangeModel model);
/// Inverse of ToString; throws common::ValidationError listing the known names.
ShortRangeModel ParseShortRangeModel(std::string_view name);

/// Electrical double layer in an electrolyte. Defaults [R, illustrative]: silica-like surfaces at neutral pH in
/// 1 mM 1:1 salt (σ = −5 mC/m², λ_D = 9.61 nm, water εr = 78.5).
struct DoubleLayerParams {
  double tip_charge_density = -0.005;     ///< σ_t, C/m²
  double sample_charge_density = -0.005;  ///< σ_s, C/m²
  double debye_length = 9.61e-9;          ///< λ_D, m
  double relative_permittivity = 78.5;    ///< εr of the electrolyte

  /// Throws common::ValidationError, struct name "double_layer".
  void ValidateOrThrow() const;
};

/// Viscous contact dissipation. 0 Pa·s (the default) means "no dissipation"; scenarios set 1e5 Pa·s
/// (docs/models.md §8).
struct ViscousContactParams {
  double sample_viscosity = 0.0;  ///< η, Pa·s, ≥ 0

  /// Throws common::ValidationError, struct name "viscous_contact".
  void ValidateOrThrow() const;
};

/// Every term of the composite. Plain aggregate, SI; defaults = docs/models.md §12 reference scenario (Si tip, native
/// oxide, on SiO₂; DMT-M; ambient capillary on; electrostatics, double layer and viscous contact off).
/// The tip radius and contact distance appear in several sub-structs (so each can be used alone); they must
/// agree with `van_der_waals.tip_radius` / `van_der_waals.cutoff_distance` for every enabled term — use
/// SetTipRadius() and SetContactDistance() to set them all at once.
struct TipSampleInteractionParams {
  VanDerWaalsParams van_der_waals{};  ///< A, R, a0 of the whole interaction
  ShortRangeModel short_range = ShortRangeModel::kDmtM;
  double reduced_modulus = 52.3e9;       ///< E*, Pa (kDmtM): Si tip on SiO₂ (docs/models.md §3)
  double lennard_jones_sigma = 0.34e-9;  ///< σ, m (kLennardJones)

  bool capillary_enabled = true;
  /// Smooth sphere by default; a rough tip (capillary.asperity_radius > 0) changes this term only, the other
  /// terms keep the sphere R.
  CapillaryParams capillary{};
  bool electrostatic_enabled = false;
  ElectrostaticParams electrostatic{};
  bool double_layer_enabled = false;
  DoubleLayerParams double_layer{};
  bool viscous_enabled = false;
  ViscousContactParams viscous{};

  /// Sets R in van_der_waals, capillary and electrostatic (not the capillary asperity radius r, which must stay < R).
  void SetTipRadius(double radius);
  /// Sets a0 in van_der_waals (cutoff), capillary (contact distance) and electrostatic (cutoff).
  void SetContactDistance(double contact_distance);

  /// Validates every enabled term and their consistency. Throws common::ValidationError; consistency errors read
  /// `tip_sample_interaction.capillary.tip_radius (10 nm) must be = van_der_waals.tip_radius (20 nm)`.
  void ValidateOrThrow() const;
};

/// The composite force split by term. Each field is {force N, ∂force/∂gap N/m}; disabled terms are zero.
template <typename T>
struct InteractionForces {
  common::ForceGradient<T> van_der_waals{};
  common::ForceGradient<T> repulsion{};
  common::ForceGradient<T> capillary{};
  common::ForceGradient<T> electrostatic{};
  common::ForceGradient<T> double_layer{};
  common::ForceGradient<T> viscous{};

  common::ForceGradient<T> Total() const {
    return van_der_waals + repulsion + capillary + electrostatic + double_layer + viscous;
  }
};

/// The constant, validated composite model, with the expensive parts precomputed. The capillary neck state is
/// owned by the caller and passed in.
class TipSampleInteraction {
 public:
  /// Validates `params` (throws common::ValidationError).
  explicit TipSampleInteraction(const TipSampleInteractionParams& params);

  const TipSampleInteractionParams& params() const { return params_; }
  /// The capillary model, or nullptr when the capillary term is disabled.
  const CapillaryModel* capillary() const { return capillary_ ? &*capillary_ : nullptr; }
  /// DMT pull-off AR/(6a0²), N (vdW adhesion alone, without capillary).
  double van_der_waals_pull_off_force() const { return pull_off_force_; }

  /// The next capillary neck state (unchanged "not formed" when the capillary term is disabled).
  CapillaryNeckState UpdateNeck(CapillaryNeckState state, double gap, double gap_rate) const noexcept {
    if (!capillary_) return CapillaryNeckState{false};
    return capillary_->UpdateNeck(state, gap, gap_rate);
  }

  /// Every term at (gap, gap_rate) for the given neck state. Never throws.
  template <typename T>
  InteractionForces<T> CalcForces(bool neck_formed, const T& gap, const T& gap_rate) const {
    using std::sqrt;
    using std::exp;
    InteractionForces<T> f;
    const double a0 = params_.van_der_waals.cutoff_distance;
    f.van_der_waals = CalcVanDerWaalsForce<T>(params_.van_der_waals, gap);
    switch (params_.short_range) {
      case ShortRangeModel::kNone:
        break;
      case ShortRangeModel::kDmtM:
        if (gap < a0) {
          const T indentation = a0 - gap;
          const T root = sqrt(indentation);
          f.repulsion = {hertz_prefactor_ * indentation * root, -1.5 * hertz_prefactor_ * root};
        }
        break;
      case ShortRangeModel::kLennardJones: {
        const bool saturated = gap < lj_floor_;
        const T d = saturated ? T(lj_floor_) : gap;
        const T d2 = d * d;
        const T d4 = d2 * d2;
        const T force = lj_prefactor_ / (d4 * d4);
        f.repulsion = {force, saturated ? T(0.0) : -8.0 * force / d};
        break;
      }
    }
    if (capillary_) f.capillary = capillary_->CalcForce<T>(neck_formed, gap);
    if (params_.electrostatic_enabled) f.electrostatic = CalcElectrostaticForce<T>(params_.electrostatic, gap);
    if (params_.double_layer_enabled) {
      const bool clamped = gap < a0;
      const T d = clamped ? T(a0) : gap;
      const T force = double_layer_prefactor_ * exp(-d / params_.double_layer.debye_length);
      f.double_layer = {force, clamped ? T(0.0) : -force / params_.double_layer.debye_length};
    }
    if (params_.viscous_enabled && gap < a0) {
      const T root = sqrt(a0 - gap);
      // F = −η√R·√(a0 − d)·ḋ.
      f.viscous = {-viscous_prefactor_ * root * gap_rate, 0.5 * viscous_prefactor_ * gap_rate / root};
    }
    return f;
  }

 private:
  TipSampleInteractionParams params_;
  std::optional<CapillaryModel> capillary_;
  double pull_off_force_ = 0.0;
  double hertz_prefactor_ = 0.0;         // (4/3)E*√R
  double lj_prefactor_ = 0.0;            // ARσ⁶/180
  double lj_floor_ = 0.0;                // σ/10
  double double_layer_prefactor_ = 0.0;  // (4πR/(εr·ε0))·σ_t·σ_s·λ_D
  double viscous_prefactor_ = 0.0;       // η√R
};

/// Free-function form of TipSampleInteraction::CalcForces.
template <typename T>
InteractionForces<T> CalcTipSampleForce(const TipSampleInteraction& model, bool neck_formed, const T& gap,
                                        const T& gap_rate) {
  return model.CalcForces<T>(neck_formed, gap, gap_rate);
}

}  // namespace nanoteleop::nanophysics
