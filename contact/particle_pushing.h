#pragma once
/// Pushing a nanoparticle with an AFM tip: which motion mode a lateral push starts (sliding, rolling, or the tip
/// slipping over the particle) and the quasi-static lateral plant of a tip pushing the particle on the sample plane.
///
/// Reference: Sitti & Hashimoto, "Controlled pushing of nanoparticles: modeling and experiments", IEEE/ASME T-Mech
/// 5(2):199–211 (2000) [L: scope and the three modes]; the mode conditions below are the reconstruction of
/// docs/models.md §4 [R], written out as a rigid-body balance in the vertical plane of the push.
///
/// Geometry (vertical plane through the push direction x, z up from the substrate). Particle radius R_p, centre at
/// height R_p; spherical tip apex radius R_t, apex at height h above the substrate, touching the particle's side.
///   sin θ = (h + R_t − R_p)/(R_t + R_p)         θ: the tip–particle contact normal below the horizontal, rad
///   z_P   = R_p·(1 + sin θ)                      height of the tip–particle contact point, m
///   ρ_c   = (R_t + R_p)·cos θ                    in-plane centre distance at which tip and particle touch, m
/// Loads. The tip pushes horizontally with F (N, > 0): the soft cantilever carries no vertical force comparable to
/// nN pushes, so only an optional vertical tip load V (N, ≥ 0, pressing the particle down) is added. At the
/// tip–particle contact the push splits into
///   N_tp = F·cos θ + V·sin θ  (compressive normal load)     T_tp = F·sin θ − V·cos θ  (tangential demand, up the
///   particle's side).
/// The particle–substrate normal load is L_ps = V + m·g + F_cap,ps (m·g the particle weight, F_cap the meniscus).
/// Contact radii under a load L with adhesion (work of adhesion W from the pair's Hamaker constant, W = A/(12π·D0²)):
///   JKR:  a³ = (R/K)[L + 3πWR + √(6πWRL + (3πWR)²)],  pull-off F_adh = (3/2)πWR      (contact/jkr.h)
///   DMT:  a³ = (R/K)(L + 2πWR),                       pull-off F_adh = 2πWR          (contact/hertz.h)
///   K = (4/3)E*, R the pair's effective radius (R_p on the substrate, R_tR_p/(R_t + R_p) tip on particle).
///   The meniscus of each pair, F_cap = 2πRγ(cosθ1 + cosθ2) (R ≫ r_K limit, docs/models.md §2.2), is an added load.
/// Critical pushes (Bowden–Tabor shear τ·π·a² per interface, docs/models.md §4):
///   sliding  F_slide = τ_ps·π·a_ps²                                   a_ps = a(L_ps)
///   rolling  moment about the front edge of the particle–substrate contact (x = a_ps):
///            F·z_P = (a_ps + R_p·cos θ)·V + a_ps·(F_adh,ps + F_cap,ps + m·g)
///            F_roll = [(a_ps + R_p·cos θ)·V + a_ps·(F_adh,ps + F_cap,ps + m·g)]/z_P
///            (the rough form F·R_p = (F_N + F_adh)·a_ps of docs/models.md §4 is the case θ = 0, V = 0)
///   sticking (the tip slips up over the particle, the particle stays): the smallest F > 0 with
///            F·sin θ − V·cos θ = τ_tp·π·a_tp(N_tp + F_cap,tp)²
///            (a unique root: the left side is linear in F, the right grows like F^{2/3}); +∞ when sin θ ≤ 0.
/// Mode = the smallest of the three critical forces (the first threshold the growing push reaches).
///
/// Lateral plant (per sub-step, quasi-static, in the sample plane, frame S): the tip axis at p_T and the particle
/// centre at p_P touch when |p_P − p_T| < ρ_c; the overlap ε = ρ_c − |p_P − p_T| loads the lateral coupling
/// (cantilever torsion/bending in series with the contact) of stiffness k_lat: F = k_lat·ε along
/// e = (p_P − p_T)/|p_P − p_T|. If F exceeds the critical force F_c of the active mode:
///   sliding, rolling: the particle moves until F = F_c (rolling translates the centre by the rolled arc) —
///             carried along the tip's motion d (since the previous step) when the tip–particle contact can hold
///             the tangential load: √((F_c·cos φ·sin θ − V·cos θ)² + (F_c·sin φ)²) ≤ τ_tp·π·a_tp(N)², cos φ = d·e,
///             N = F_c·cos φ·cos θ + V·sin θ + F_cap,tp; the offset of the line of centres is then kept and the
///             reaction is −F_c·d. Otherwise it slips off along e, where an off-centre push grows (the lateral
///             instability of pushing a sphere with a sphere: dy/dx = y/ρ).
///   sticking: the particle stays, the tip rides over it (the lateral force drops to 0 until the tip has left the
///             particle's footprint, |p_P − p_T| ≥ ρ_c).
/// Below the threshold the reaction on the tip is f_T_S = −F·e. No contact when h ≥ 2R_p (the apex passes above
/// the particle).
///
/// Sign convention: forces are magnitudes (N, ≥ 0) except the tip reaction f_T_S, a vector in S.
/// Units: SI (m, N, Pa, J/m², rad). Validity: rigid-body quasi-static pushing, a ≪ R, a single asperity per
/// interface with constant τ; the tip–particle contact is assumed not to limit sliding or rolling unless its own
/// threshold is lower; in-plane spinning of the particle (an off-centre push) is not modelled.
/// Scalars: the closed forms (contact radius, adhesion, sin θ, F_roll) are templates on the scalar (double or
/// ceres::Jet, for identification); the thresholds with the bisected sticking root and the plant are double and
/// noexcept, allocation-free (per sub-step). Configuration (MakeParticlePushingParams, ValidateOrThrow) throws.

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

#include "common/physical_constants.h"
#include "contact/hertz.h"
#include "contact/jkr.h"
#include "nanophysics/materials.h"

namespace nanoteleop::contact {

/// Contact law of both pushing interfaces.
enum class PushingContactLaw { kJkr, kDmt };
/// "jkr", "dmt".
std::string_view ToString(PushingContactLaw law);
/// Inverse of ToString; throws common::ValidationError listing the known names.
PushingContactLaw ParsePushingContactLaw(std::string_view name);

/// What the particle does under the push. kNone: no contact, or the push is below every threshold.
enum class PushingMode : std::uint8_t { kNone = 0, kSliding, kRolling, kSticking };
/// "none", "sliding", "rolling", "sticking".
std::string_view ToString(PushingMode mode);

/// One contact interface (tip–particle or particle–substrate), SI.
struct PushingInterface {
  double reduced_modulus = 62.6e9;   ///< E*, Pa (> 0). Default Au on Si (docs/models.md §3 table).
  double effective_radius = 14e-9;   ///< R, m (> 0).
  double work_of_adhesion = 0.157;   ///< W, J/m² (>= 0). Default √(A_Au·A_Si)/(12π·D0²).
  double capillary_force = 0.0;      ///< F_cap, N (>= 0), meniscus load added to the normal load.
  double shear_strength = 100e6;     ///< τ, Pa (> 0). Default 100 MPa (docs/models.md §12).
};

/// The constant model of one pushing configuration. Plain aggregate, SI; build it with MakeParticlePushingParams.
struct ParticlePushingParams {
  PushingContactLaw contact_law = PushingContactLaw::kJkr;
  double tip_radius = 20e-9;         ///< R_t, m (> 0)
  double particle_radius = 14e-9;    ///< R_p, m (> 0)
  double tip_vertical_load = 0.0;    ///< V, N (>= 0), the tip pressing the particle down
  double particle_weight = 0.0;      ///< m·g, N (>= 0)
  double lateral_stiffness = 2.0;    ///< k_lat of the lateral plant, N/m (> 0)
  PushingInterface tip_particle{};
  PushingInterface particle_substrate{};

  /// Messages read "particle_pushing.particle_radius (-14 nm) must be > 0".
  void ValidateOrThrow() const;
};

/// Configuration-time inputs from materials (MakeParticlePushingParams).
struct ParticlePushingSetup {
  PushingContactLaw contact_law = PushingContactLaw::kJkr;
  nanophysics::Material tip = nanophysics::FindMaterial("silicon");
  nanophysics::Material particle = nanophysics::FindMaterial("gold");
  nanophysics::Material substrate = nanophysics::FindMaterial("silicon");
  double tip_radius = 20e-9;                        ///< m
  double particle_radius = 14e-9;                   ///< m
  double tip_vertical_load = 0.0;                   ///< N
  double lateral_stiffness = 2.0;                   ///< N/m
  double tip_particle_shear_strength = 100e6;       ///< Pa
  double particle_substrate_shear_strength = 100e6; ///< Pa
  double contact_distance = common::kUniversalContactSeparation;  ///< D0 of W = A/(12π·D0²), m
  bool capillary = false;                           ///< add the meniscus load of each pair
  double surface_tension = common::kWaterSurfaceTension25C;  ///< γ, N/m
  double gravity = common::kStandardGravity;        ///< g, m/s²
};

/// E* from the materials' moduli, W = √(A1·A2)/(12π·D0²) per pair, F_cap = max(0, 2πRγ(cosθ1 + cosθ2)) when
/// `capillary`, m·g = (4/3)πR_p³ρg. Validates the result (throws common::ValidationError).
ParticlePushingParams MakeParticlePushingParams(const ParticlePushingSetup& setup);

/// Contact radius a under load L (N, compressive > 0, adhesion included by the law), m; 0 below pull-off.
template <typename T>
T CalcPushingContactRadius(PushingContactLaw law, const T& reduced_modulus, const T& radius,
                           const T& work_of_adhesion, const T& load) {
  return law == PushingContactLaw::kJkr
             ? CalcJkrContactRadiusFromLoad(reduced_modulus, radius, work_of_adhesion, load)
             : CalcDmtContactRadiusFromLoad(reduced_modulus, radius, work_of_adhesion, load);
}

/// Pull-off magnitude F_adh (N, > 0 for W > 0): (3/2)πWR (JKR) or 2πWR (DMT).
template <typename T>
T CalcPushingAdhesionForce(PushingContactLaw law, const T& radius, const T& work_of_adhesion) {
  return law == PushingContactLaw::kJkr ? T(-CalcJkrPullOffForce(radius, work_of_adhesion))
                                        : T(-CalcDmtPullOffForce(radius, work_of_adhesion));
}

/// sin θ = (h + R_t − R_p)/(R_t + R_p), dimensionless (h: tip apex height above the substrate, m).
template <typename T>
T CalcPushingContactSine(const T& tip_radius, const T& particle_radius, const T& tip_height) {
  return (tip_height + tip_radius - particle_radius) / (tip_radius + particle_radius);
}

/// F_roll = [(a_ps + R_p·cos θ)·V + a_ps·F_hold]/(R_p·(1 + sin θ)), N, with F_hold = F_adh,ps + F_cap,ps + m·g
/// (N) the load acting at the centre of the particle–substrate contact of radius a_ps (m).
template <typename T>
T CalcRollingPushForce(const T& particle_radius, const T& sin_theta, const T& substrate_contact_radius,
                       const T& tip_vertical_load, const T& hold_force) {
  using std::sqrt;
  const T cos_theta = sqrt(1.0 - sin_theta * sin_theta);
  return ((substrate_contact_radius + particle_radius * cos_theta) * tip_vertical_load +
          substrate_contact_radius * hold_force) /
         (particle_radius * (1.0 + sin_theta));
}

/// The three critical pushes and the mode of one tip height. All forces N, lengths m, θ rad.
struct PushingThresholds {
  double sin_theta = 0.0;           ///< sin θ
  double contact_height = 0.0;      ///< z_P, m
  double contact_distance = 0.0;    ///< ρ_c, m
  double substrate_load = 0.0;      ///< L_ps, N
  double substrate_contact_radius = 0.0;  ///< a_ps, m
  double substrate_adhesion = 0.0;  ///< F_adh,ps, N
  double sliding_force = 0.0;       ///< F_slide, N
  double rolling_force = 0.0;       ///< F_roll, N
  double sticking_force = 0.0;      ///< F_stick, N (+∞ when sin θ ≤ 0)
  PushingMode mode = PushingMode::kNone;  ///< argmin; kNone when the tip is above the particle (h ≥ 2R_p)
  double critical_force = 0.0;      ///< the smallest of the three, N (0 for kNone)
};

/// Thresholds at tip height h (m, >= 0; values below 0 are treated as 0, the tip touching the substrate).
/// noexcept, no allocation (the sticking root is bracketed and bisected in a fixed number of steps).
PushingThresholds CalcPushingThresholds(const ParticlePushingParams& params, double tip_height) noexcept;

/// State of the lateral plant, owned by the caller.
struct ParticlePushState {
  Eigen::Vector2d p_PS = Eigen::Vector2d::Zero();  ///< particle centre in the sample plane, m (S)
  bool riding_over = false;     ///< sticking: the tip is riding over the particle
  double rolled_angle = 0.0;    ///< accumulated rolling angle, rad (rolled arc / R_p)
  double travelled = 0.0;       ///< path length the particle moved, m
  Eigen::Vector2d previous_p_TS = Eigen::Vector2d::Zero();  ///< tip axis of the previous step, m (S)
  bool has_previous_tip = false;
};

/// What one plant step did.
struct ParticlePushStep {
  PushingMode mode = PushingMode::kNone;  ///< active mode (kNone: no contact, or the push below the threshold)
  double push_force = 0.0;                ///< F, N (>= 0)
  Eigen::Vector2d f_T_S = Eigen::Vector2d::Zero();  ///< reaction on the tip, N (S)
  bool in_contact = false;
  PushingThresholds thresholds{};        ///< filled only in contact (the sticking root costs a solve)
};

/// One quasi-static sub-step with the tip axis at p_TS (m, S) and apex height h (m). noexcept, no allocation.
ParticlePushStep StepParticlePush(const ParticlePushingParams& params, const Eigen::Vector2d& p_TS,
                                  double tip_height, ParticlePushState* state) noexcept;

}  // namespace nanoteleop::contact
