#pragma once
/// One selectable elastic–adhesive contact law for a gap-based tip–sample (or particle) composite.
///
/// Model                Force on the displacement-stable branch              Branch lower end δ_min
///   kHertz             F = (4/3)E*√R·δ^{3/2}                                 0
///   kDmt               F = (4/3)E*√R·δ^{3/2} − 2πRW                          0
///   kJkr               F(a(δ)), δ = a²/R − √(2πWa/E*) (contact/jkr.h)        −3a_d²/R, a_d = a0/36^{1/3}
///   kMaugisDugdale     full Maugis (1992) solution (contact/maugis_dugdale.h) min δ̄ of the solution
/// Conventions: indentation δ (m) > 0 compresses the bodies; δ = 0 is the Hertzian touching point. In a gap-based
/// composite δ = a0 − gap (a0 = the contact gap, e.g. 0.165 nm for DMT-M), so ∂F/∂gap = −dF/dδ.
/// F (N) > 0 repulsive, < 0 attractive. E* (Pa), R (m), W (J/m²), G* (Pa), z0 (m).
/// `CalcContactForce` returns ForceGradient{F, dF/dδ} — NOTE: here gradient is with respect to indentation,
/// unlike the gap gradient of every other force law; `CalcContactForceAtGap` returns the usual ∂F/∂gap.
/// Below δ_min (and for Hertz/DMT, below 0) the laws return zero force and stiffness: the attraction outside
/// contact belongs to the long-range force laws. For JKR and Maugis–Dugdale the branch between δ_min and 0 is
/// reached only on retraction; `ContactBranchState` tracks that hysteresis for the caller.
/// Lateral contact stiffness k_lat = 8G*·a [Johnson §7; Lantz et al. 1997].
/// Validity: see the model headers (Hertz: no adhesion; DMT λ < 0.1; JKR λ > 5; Maugis–Dugdale any λ in
/// [1e-3, 1e3]). Sphere–sphere contacts (particle on substrate, tip on particle) enter through R = R1R2/(R1+R2).
/// Templates: T = double or ceres::Jet. For kMaugisDugdale the solution is computed in double and a Jet is
/// propagated to first order in δ only (value and dF/dδ exact; the Jet part of the returned stiffness uses a
/// central difference of the analytic stiffness, relative step 1e-5); its parameters (E*, R, W) are not
/// differentiable. Hertz, DMT and JKR are exact in T.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <type_traits>

#include "common/force_gradient.h"
#include "contact/contact_solution.h"
#include "contact/effective_properties.h"
#include "contact/hertz.h"
#include "contact/jkr.h"
#include "contact/maugis_dugdale.h"

namespace nanoteleop::contact {

enum class ContactModel { kHertz, kDmt, kJkr, kMaugisDugdale };

/// "hertz", "dmt", "jkr", "maugis_dugdale".
std::string_view ContactModelName(ContactModel model) noexcept;
/// Inverse of ContactModelName; throws common::ValidationError for an unknown name
/// (`contact.model ("hertzian") must be one of hertz, dmt, jkr, maugis_dugdale`).
ContactModel ParseContactModel(std::string_view name);

/// Effective parameters of one contact. Build from materials and radii with MakeContactParams.
/// Defaults: Si tip (169 GPa, 0.22) of R = 20 nm on fused SiO₂ (72 GPa, 0.17), DMT, W = 0.0633 J/m²
/// (docs/models.md V3).
struct ContactParams {
  ContactModel model = ContactModel::kDmt;
  double reduced_modulus = 52.3e9;          ///< E*, Pa (> 0).
  double effective_radius = 20e-9;          ///< R, m (> 0, finite).
  double work_of_adhesion = 0.0633;         ///< W, J/m² (>= 0; > 0 for kMaugisDugdale).
  double effective_shear_modulus = 11.7e9;  ///< G*, Pa (> 0), for the lateral stiffness only.
  double equilibrium_separation = 0.3e-9;   ///< z0, m (> 0), for the Maugis parameter only.

  /// Messages read "contact.effective_radius (-20 nm) must be > 0". For kMaugisDugdale also requires
  /// W > 0 and 1e-3 <= λ <= 1e3.
  void ValidateOrThrow() const;
};

/// Effective parameters of `pair` (E*, G*, R = R1R2/(R1+R2), W, z0) for `model`.
ContactParams MakeContactParams(const ContactPair& pair, ContactModel model);

/// Tabor μ and Maugis λ of the params (contact/maugis_dugdale.h).
double CalcTaborParameter(const ContactParams& params);
double CalcMaugisParameter(const ContactParams& params);
/// The Johnson–Greenwood recommendation for these params.
AdhesionRegime RecommendAdhesionRegime(const ContactParams& params);

/// Load-control pull-off force, N (<= 0): Hertz 0, DMT −2πRW, JKR −(3/2)πWR, Maugis–Dugdale from the full solution.
double CalcPullOffForce(const ContactParams& params);
/// Lower end δ_min of the displacement-stable branch, m (see the table above).
double CalcMinimumIndentation(const ContactParams& params);
/// Contact radius on the load-stable branch under load F (N), m; 0 below pull-off.
double CalcContactRadiusFromLoad(const ContactParams& params, double load);

/// Hysteresis of the contact branch, owned by the caller: the contact forms when δ reaches 0 on approach and
/// breaks when δ falls below CalcMinimumIndentation on retraction. (The gap-based composite joined to van der
/// Waals has its own gap rule, TipSampleContact::UpdateContactBranch in contact/tip_sample_contact.h.)
struct ContactBranchState {
  bool in_contact = false;
};
/// Updates `state` for the new indentation; returns state->in_contact. `minimum_indentation` is
/// CalcMinimumIndentation(params), computed once by the caller. Never throws or allocates.
bool UpdateContactBranch(double minimum_indentation, double indentation, ContactBranchState* state);

namespace internal {
ContactSolution<double> CalcMaugisDugdaleContact(const ContactParams& params, double indentation);
}  // namespace internal

/// Force, stiffness dF/dδ and contact radius at indentation δ (m) on the displacement-stable branch.
template <typename T>
ContactSolution<T> CalcContact(const ContactParams& params, const T& indentation) {
  const T e(params.reduced_modulus);
  const T r(params.effective_radius);
  const T w(params.work_of_adhesion);
  switch (params.model) {
    case ContactModel::kHertz:
      return CalcHertzContact(e, r, indentation);
    case ContactModel::kDmt:
      return CalcDmtContact(e, r, w, indentation);
    case ContactModel::kJkr:
      return CalcJkrContact(e, r, w, indentation);
    case ContactModel::kMaugisDugdale: {
      if constexpr (std::is_same_v<T, double>) {
        return internal::CalcMaugisDugdaleContact(params, indentation);
      } else {
        const double d0 = internal::ScalarValue(indentation);
        const ContactSolution<double> s0 = internal::CalcMaugisDugdaleContact(params, d0);
        ContactSolution<T> out;
        out.in_contact = s0.in_contact;
        if (!s0.in_contact) return out;
        const double h = 1e-5 * std::max(std::abs(d0), CalcMaugisDugdaleScales(params.reduced_modulus,
                                                                              params.effective_radius,
                                                                              params.work_of_adhesion)
                                                             .indentation);
        const ContactSolution<double> plus = internal::CalcMaugisDugdaleContact(params, d0 + h);
        const ContactSolution<double> minus = internal::CalcMaugisDugdaleContact(params, d0 - h);
        const double curvature =
            plus.in_contact && minus.in_contact ? (plus.stiffness - minus.stiffness) / (2.0 * h) : 0.0;
        const double radius_slope = plus.in_contact && minus.in_contact
                                        ? (plus.contact_radius - minus.contact_radius) / (2.0 * h)
                                        : 0.0;
        const T dd = indentation - d0;
        out.force = s0.force + s0.stiffness * dd;
        out.stiffness = s0.stiffness + curvature * dd;
        out.contact_radius = s0.contact_radius + radius_slope * dd;
        return out;
      }
    }
  }
  return {};
}

/// {F, dF/dδ} at indentation δ. gradient is dF/dδ (N/m), i.e. −∂F/∂gap.
template <typename T>
common::ForceGradient<T> CalcContactForce(const ContactParams& params, const T& indentation) {
  const ContactSolution<T> s = CalcContact(params, indentation);
  return {s.force, s.stiffness};
}

/// {F, ∂F/∂gap} at a gap, with δ = contact_gap − gap (contact_gap = a0, m). gradient = −dF/dδ (docs/conventions.md).
template <typename T>
common::ForceGradient<T> CalcContactForceAtGap(const ContactParams& params, const T& gap, double contact_gap) {
  const ContactSolution<T> s = CalcContact(params, T(contact_gap - gap));
  return {s.force, T(-s.stiffness)};
}

/// Contact radius a(δ), m (0 below the branch).
template <typename T>
T CalcContactRadius(const ContactParams& params, const T& indentation) {
  return CalcContact(params, indentation).contact_radius;
}

/// Normal contact stiffness dF/dδ, N/m (0 below the branch).
template <typename T>
T CalcNormalContactStiffness(const ContactParams& params, const T& indentation) {
  return CalcContact(params, indentation).stiffness;
}

/// Lateral (tangential) contact stiffness k_lat = 8G*·a, N/m, for a contact radius a (m).
template <typename T>
T CalcLateralContactStiffness(const ContactParams& params, const T& contact_radius) {
  return 8.0 * params.effective_shear_modulus * contact_radius;
}

}  // namespace nanoteleop::contact
