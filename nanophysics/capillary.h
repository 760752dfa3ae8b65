#pragma once
/// Capillary (water meniscus) force between the tip apex and a flat sample, with neck hysteresis. The tip is a
/// smooth sphere of radius R (default) or a sphere carrying one hemispherical asperity at its apex (rough tip).
///
/// Equations [docs/models.md §2.2]:
///   Kelvin radius          r_K = γ·V_m/(R_g·T·|ln RH|)                          (m; 0.78 nm at 50 % RH, 20 °C)
///   meniscus height        h_m = r_K·(cosθ1 + cosθ2) = r_K·Σ                     (= neck formation gap g_f)
///   contact force, smooth  F0  = 2πRγΣ                                          (N; 4πRγcosθ for equal angles)
///   contact force, rough   F0  = 2πγ·max(r·Σ, R·(Σ − h/r_K))                    (see "Rough tip" below)
///   rupture distance       D_rup: user value, or by default
///                            kLinear:            max(13.8·a0, g_f)   (13.8·a0 = 2.277 nm is pyDAMPF's D_c)
///                            kCircularMeniscus:  a0 + h_m            (where the Laplace force reaches 0)
///   distance laws, neck formed (d = gap):
///     kLinear (default, pyDAMPF/dForce `capilar` shape, continuous at rupture):
///        F = −F0                            for d ≤ a0
///        F = −F0·(D_rup − d)/(D_rup − a0)   for a0 < d < D_rup,   ∂F/∂d = F0/(D_rup − a0)
///        F = 0                              for d ≥ D_rup
///     kCircularMeniscus (Laplace pressure γ/r_K of a meniscus of curvature radius r_K times the wetted area):
///        smooth: F = −2πRγ[Σ − (d − a0)/r_K], clipped at 0 (F never repulsive), −F0 for d ≤ a0,
///        ∂F/∂d = 2πRγ/r_K; 0 for d ≥ D_rup.
///        rough:  F = −(2πγ/r_K)·max(r·x, R·(x − h)) with x = h_m − (d − a0) > 0, −F0 for d ≤ a0, 0 for x ≤ 0;
///        ∂F/∂d = 2πγr/r_K on the asperity branch, 2πγR/r_K once the sphere is wetted.
///   No neck: F = 0.
///
/// Rough tip (sphere with one asperity; geometry of Rabinovich et al. 2002, force law of Butt & Kappl 2009):
/// a hemispherical asperity of radius r < R sits on the apex of the sphere and protrudes a height h ≥ 0 beyond it;
/// the gap d is measured at the asperity apex (it touches the sample at d = a0). In the Derjaguin (paraboloid)
/// approximation the gap under the tip at radial distance ρ is D + min(ρ²/(2r), h + ρ²/(2R)), D = d − a0. The
/// meniscus (Kelvin radius r_K, azimuthal curvature neglected) fills the region where that gap is ≤ h_m, and the
/// Laplace pressure γ/r_K acting on it gives F = −(γ/r_K)·πρ_w², ρ_w the wetted radius:
///   x ≤ z_c = hR/(R − r): only the asperity is wetted, πρ_w² = 2πr·x  → F0 = 2πrγΣ, independent of RH;
///   x >  z_c:             the meniscus reaches the sphere, πρ_w² = 2πR(x − h) → F0 = 2πRγ(Σ − h/r_K),
/// the larger of the two being the actual area (they meet at x = z_c). Pull-off therefore rises with RH from the
/// asperity value 2πrγΣ (small r_K) towards the smooth-sphere value 2πRγΣ (r_K ≫ h), which it reaches at h = 0.
/// A sphere-plane gap D with a constant-curvature meniscus, F = 2πRγΣ(1 − D/(r_K·Σ)), is Butt & Kappl's form; here
/// D = h is the asperity height.
///
/// Hysteresis, state owned by the caller (CapillaryNeckState): on approach (gap rate ≤ 0) the neck forms once the
/// gap is ≤ g_f; it then persists, including on retraction, until the gap reaches D_rup (≥ g_f), where it
/// ruptures. Approach therefore sees no capillary force until g_f, retraction feels it out to D_rup.
///
/// Sign convention: F ≤ 0 (attractive); ∂F/∂gap ≥ 0.
/// Units: γ N/m, angles rad, V_m m³/mol, T K, RH fraction in [0, 1), R/r/h/a0/D_rup m, F N, gradient N/m.
/// Validity: R ≫ r_K (the smooth contact force is then humidity independent); non-volatile-free water film,
/// equilibrium condensation. Rough tip: paraboloid apexes (wetted radius ρ_w ≪ R, z_c ≪ r), azimuthal meniscus
/// curvature negligible (ρ_w ≫ r_K), one asperity dominating the contact (random multi-asperity roughness is not
/// modelled); at 90 % RH on a 20 nm sphere ρ_w approaches R, the same edge as for the smooth sphere. Van der Waals
/// and contact mechanics still see the sphere R.
/// Angles ≥ 90° on both surfaces make Σ ≤ 0: no attractive neck exists, the model then never forms one and returns
/// zero force. RH = 0 (dry gas) is allowed and means no condensation (r_K = 0, no neck). RH = 1 is refused
/// (r_K = ∞).
/// References: Israelachvili ch. 17; Butt & Kappl, "Normal capillary forces", Adv. Colloid Interface Sci. 146
/// (2009) 48 (sphere–plane at distance D, constant Kelvin radius); Rabinovich et al., "Capillary forces between
/// surfaces with nanoscale roughness", Adv. Colloid Interface Sci. 96 (2002) 213 (sphere with a nanoscale
/// asperity); Xiao & Qian, Langmuir 16 (2000) 8153 (RH dependence of AFM tip adhesion); Kelvin equation
/// (SklogWiki); pyDAMPF `pyDAMPF.f90` subroutine `capilar` (hysteresis and D_c = 13.8·a0);
/// docs/models.md §2.2, V4, V5 and "Capillary".

#include <cmath>
#include <string_view>

#include "common/force_gradient.h"
#include "common/physical_constants.h"

namespace nanoteleop::nanophysics {

enum class CapillaryDistanceLaw {
  kLinear,            ///< linear decay from −F0 at a0 to 0 at D_rup (default)
  kCircularMeniscus,  ///< Laplace/Kelvin circular meniscus, slope 2πRγ/r_K
};

/// "linear", "circular_meniscus".
std::string_view ToString(CapillaryDistanceLaw law);
/// Inverse of ToString; throws common::ValidationError listing the known names.
CapillaryDistanceLaw ParseCapillaryDistanceLaw(std::string_view name);

/// Plain aggregate, SI. Defaults: docs/models.md §12 (water, θ = 20° on both surfaces, RH 40 %, R = 20 nm, 25 °C).
struct CapillaryParams {
  double surface_tension = common::kWaterSurfaceTension25C;  ///< γ of the liquid, N/m
  double tip_contact_angle = 20.0 * common::kPi / 180.0;     ///< θ1, rad, in [0, π]
  double sample_contact_angle = 20.0 * common::kPi / 180.0;  ///< θ2, rad, in [0, π]
  double molar_volume = common::kWaterMolarVolume;           ///< V_m, m³/mol
  double temperature = common::kRoomTemperature;             ///< T, K
  double relative_humidity = 0.4;                            ///< RH = p/p0, in [0, 1)
  double tip_radius = 20e-9;                                 ///< R, m
  double contact_distance = common::kUniversalContactSeparation;  ///< a0, m
  /// D_rup, m. A value ≤ 0 selects the default of the distance law (see the header comment); a user value must
  /// be ≥ the formation gap g_f and > a0.
  double rupture_distance = 0.0;
  CapillaryDistanceLaw distance_law = CapillaryDistanceLaw::kLinear;
  /// r, m: radius of the apex asperity of the rough tip; 0 (default) = smooth sphere, otherwise 0 < r < R.
  double asperity_radius = 0.0;
  /// h, m: how far the asperity apex protrudes beyond the sphere, ≥ 0; must be 0 without an asperity.
  double asperity_height = 0.0;

  bool has_asperity() const { return asperity_radius > 0.0; }

  /// Throws common::ValidationError, struct name "capillary".
  void ValidateOrThrow() const;
};

/// Caller-owned hysteresis state.
struct CapillaryNeckState {
  bool formed = false;
};

/// r_K = γ·V_m/(R_g·T·|ln RH|), m. Returns 0 for RH = 0 (no condensation). Arguments are not validated.
double CalcKelvinRadius(double surface_tension, double molar_volume, double temperature, double relative_humidity);
double CalcKelvinRadius(const CapillaryParams& params);

/// F0 = 2πRγ(cosθ1 + cosθ2), N: the magnitude of the attractive force in contact (≤ 0 means no attractive neck).
double CalcMeniscusContactForce(double tip_radius, double surface_tension, double tip_contact_angle,
                                double sample_contact_angle);

/// F0 of the configured tip, N: 2πRγΣ for the smooth sphere, 2πγ·max(r·Σ, R·(Σ − h/r_K)) with an asperity
/// (header comment; ≤ 0 means no attractive neck). Arguments are not validated.
double CalcCapillaryContactForce(const CapillaryParams& params);

/// g_f = r_K·(cosθ1 + cosθ2), m; 0 when no neck can form (RH = 0 or cosθ1 + cosθ2 ≤ 0).
double CalcNeckFormationGap(const CapillaryParams& params);

/// D_rup, m: `rupture_distance` if > 0, else the default of `distance_law` (see the header comment).
double CalcRuptureDistance(const CapillaryParams& params);

/// The derived, per-tick-ready capillary model: validated parameters plus r_K, g_f, D_rup and F0 computed once.
/// Constant; the neck state lives outside (CapillaryNeckState).
class CapillaryModel {
 public:
  /// Validates `params` (throws common::ValidationError).
  explicit CapillaryModel(const CapillaryParams& params);

  const CapillaryParams& params() const { return params_; }
  double kelvin_radius() const { return kelvin_radius_; }        ///< r_K, m
  double formation_gap() const { return formation_gap_; }        ///< g_f, m
  double rupture_distance() const { return rupture_distance_; }  ///< D_rup, m
  /// F0, N (CalcCapillaryContactForce), clipped at 0 (magnitude of the contact force).
  double contact_force() const { return contact_force_; }
  /// False when no attractive neck can exist (RH = 0, or cosθ1 + cosθ2 ≤ 0).
  bool can_form_neck() const { return can_form_neck_; }

  /// The next neck state. Forms when not formed, gap_rate ≤ 0 (approaching or at rest) and gap ≤ g_f;
  /// ruptures when gap ≥ D_rup. `gap` m, `gap_rate` m/s (only its sign is used).
  CapillaryNeckState UpdateNeck(CapillaryNeckState state, double gap, double gap_rate) const noexcept {
    if (!can_form_neck_) return CapillaryNeckState{false};
    if (state.formed) {
      if (gap >= rupture_distance_) state.formed = false;
    } else if (gap_rate <= 0.0 && gap <= formation_gap_) {
      state.formed = true;
    }
    return state;
  }

  /// The capillary force at `gap` for the given neck state. Never throws.
  template <typename T>
  common::ForceGradient<T> CalcForce(bool neck_formed, const T& gap) const {
    const double a0 = params_.contact_distance;
    if (!neck_formed || !can_form_neck_ || gap >= rupture_distance_) return {T(0.0), T(0.0)};
    if (gap <= a0) return {T(-contact_force_), T(0.0)};
    if (params_.distance_law == CapillaryDistanceLaw::kLinear) {
      const double slope = contact_force_ / (rupture_distance_ - a0);
      return {-slope * (rupture_distance_ - gap), T(slope)};
    }
    if (params_.has_asperity()) return CalcRoughTipLaplaceForce(gap - a0);
    // kCircularMeniscus: F = −F0 + 2πRγ(d − a0)/r_K, clipped at 0.
    const double slope = 2.0 * common::kPi * params_.tip_radius * params_.surface_tension / kelvin_radius_;
    const T force = -contact_force_ + slope * (gap - a0);
    if (force >= 0.0) return {T(0.0), T(0.0)};
    return {force, T(slope)};
  }

 private:
  /// Rough-tip circular-meniscus law at D = d − a0 > 0: −(2πγ/r_K)·max(r·x, R·(x − h)), x = h_m − D.
  template <typename T>
  common::ForceGradient<T> CalcRoughTipLaplaceForce(const T& separation) const {
    const T depth = formation_gap_ - separation;
    if (depth <= 0.0) return {T(0.0), T(0.0)};
    const double pressure_factor = 2.0 * common::kPi * params_.surface_tension / kelvin_radius_;
    const double r = params_.asperity_radius;
    const double R = params_.tip_radius;
    const T asperity_only = r * depth;
    const T sphere_wetted = R * (depth - params_.asperity_height);
    if (asperity_only >= sphere_wetted) return {-pressure_factor * asperity_only, T(pressure_factor * r)};
    return {-pressure_factor * sphere_wetted, T(pressure_factor * R)};
  }

  CapillaryParams params_;
  double kelvin_radius_ = 0.0;
  double formation_gap_ = 0.0;
  double rupture_distance_ = 0.0;
  double contact_force_ = 0.0;
  bool can_form_neck_ = false;
};

/// Free-function forms of CapillaryModel::UpdateNeck and CapillaryModel::CalcForce.
inline CapillaryNeckState UpdateCapillaryNeck(const CapillaryModel& model, CapillaryNeckState state, double gap,
                                              double gap_rate) noexcept {
  return model.UpdateNeck(state, gap, gap_rate);
}
template <typename T>
common::ForceGradient<T> CalcCapillaryForce(const CapillaryModel& model, bool neck_formed, const T& gap) {
  return model.CalcForce<T>(neck_formed, gap);
}

}  // namespace nanoteleop::nanophysics
