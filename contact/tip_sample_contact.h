#pragma once
/// The gap-based tip–sample force used by the CLI and the slave plant: the long-range terms of
/// nanophysics::TipSampleInteraction (van der Waals, capillary, electrostatic, double layer, viscous) plus one
/// contact-mechanics law of contact/contact_model.h for the repulsive (and adhesive) contact.
///
/// Out of contact the force is the sum of the long-range terms. In contact the van der Waals term is held at its
/// value at the formation gap d_f and the `contact` term is chosen so that van der Waals + contact is
///
///   model            van der Waals + contact, in contact            indentation δ       d_f       d_r
///   hertz            F_vdW(a0) + (4/3)E*√R·δ^{3/2}  (= DMT-M)        a0 − d              a0        a0
///   dmt              (4/3)E*√R·δ^{3/2} − 2πRW                        a0 − d              a0        a0
///   jkr              F_JKR(δ), displacement-stable branch            d_f + δ_s − d       matched   d_f + δ_s − δ_min
///   maugis_dugdale   F_MD(δ), displacement-stable branch (Maugis)    d_f + δ_s − d       matched   d_f + δ_s − δ_min
///
/// (a0 = the intermolecular distance `van_der_waals.cutoff_distance`; with the default W = A/(12π·a0²) dmt and
/// hertz coincide, 2πRW = AR/(6a0²); for dmt with another W the law keeps its step at a0, as DMT defines it.)
///
/// Matching of the adhesive laws to the outside law (jkr, maugis_dugdale). JKR has no force outside contact
/// (infinitely short-ranged adhesion) and the Maugis–Dugdale outside-contact regime needs the Dugdale zone beyond
/// the contact [Greenwood, Proc. R. Soc. A 453, 1277 (1997); Barthel, J. Phys. D 41, 163001 (2008)]; here the
/// outside law is the project's van der Waals term, and the contact law is joined to it so that the force is
/// continuous where the contact forms. This matching is nanoteleop's documented choice (docs/models.md §3), not a
/// result of those papers: the contact snaps in where the outside attraction equals the contact law's own force
/// at the start of its branch. With F_c(δ) the contact branch and F_c(0) its force at
/// δ = 0 (JKR −(4/3)πRW [Johnson, Kendall & Roberts, Proc. R. Soc. A 324, 301 (1971)]; M–D from Maugis,
/// JCIS 150, 243 (1992)):
///   if F_vdW(a0) ≤ F_c(0):  δ_s = 0 and d_f ≥ a0 solves F_vdW(d_f) = F_c(0)      (contact forms beyond a0)
///   otherwise:             d_f = a0 and δ_s > 0 solves F_c(δ_s) = F_vdW(a0)    (weak van der Waals: the contact
///                                                                               forms already compressed)
/// Both are solved once at construction (bisection to rounding). So van der Waals jump-in physics is intact
/// (the outside law is unchanged for d ≥ d_f), and F is continuous at d_f; its gradient is not (the contact
/// stiffness starts there).
/// Contact branch (hysteresis, state owned by the caller, see UpdateContactBranch): a tip that is not in contact
/// makes contact when d < d_f; in contact it stays on the contact law through the JKR neck (δ < 0, d > d_f) until
/// d ≥ d_r, the lower end δ_min of the displacement-stable branch (CalcMinimumIndentation, taken 1e-9·|δ_min|
/// inside it so that the branch solvers still converge there). A slave leaves the branch earlier where it loses
/// stability (the fold ∂F/∂d = k_c of its lever; the load-controlled pull-off −(3/2)πRW for JKR, the minimum of
/// F̄ for M–D, on a soft lever). At d_r the contact law ends with a step to the outside law (the neck breaks).
/// For hertz and dmt d_f = d_r = a0 and the branch state does not matter; jkr with W = 0 is the Hertz law and is
/// joined like hertz.
///
/// Sign: F < 0 attractive. Units: N and N/m (gradient = ∂F/∂gap), gaps and δ in m. T = double or ceres::Jet; the
/// matching constants (d_f, δ_s, d_r, F_vdW(d_f)) are doubles, so Jets differentiate with respect to the gap only.
/// Validity: that of the contact law (contact_model.h; JKR for λ > 5, Maugis–Dugdale for any λ on the adhesion map
/// of Johnson & Greenwood, JCIS 192, 326 (1997)) and of the van der Waals law; the matching needs an
/// attractive van der Waals law that increases monotonically to 0 with the gap (all laws of van_der_waals.h).

#include "common/force_gradient.h"
#include "contact/contact_model.h"
#include "nanophysics/tip_sample_interaction.h"

namespace nanoteleop::contact {

struct TipSampleContactParams {
  /// Long-range terms. `short_range` must be kNone: the contact law below supplies the repulsion.
  nanophysics::TipSampleInteractionParams interaction{};
  /// The contact law; `effective_radius` is R (tip against a plane) or R1R2/(R1+R2) (tip on a particle).
  ContactParams contact{};

  TipSampleContactParams() { interaction.short_range = nanophysics::ShortRangeModel::kNone; }
  /// Validates both parts and that `short_range` is kNone.
  void ValidateOrThrow() const;
};

/// Every term at one gap, in N and N/m.
template <typename T>
struct TipSampleForces {
  common::ForceGradient<T> van_der_waals{};
  common::ForceGradient<T> capillary{};
  common::ForceGradient<T> electrostatic{};
  common::ForceGradient<T> double_layer{};
  common::ForceGradient<T> viscous{};
  common::ForceGradient<T> contact{};

  common::ForceGradient<T> Total() const {
    return van_der_waals + capillary + electrostatic + double_layer + viscous + contact;
  }
};

/// Constant, validated model; the capillary neck state and the contact-branch state are owned by the caller.
class TipSampleContact {
 public:
  explicit TipSampleContact(const TipSampleContactParams& params);

  const TipSampleContactParams& params() const { return params_; }
  const nanophysics::TipSampleInteraction& interaction() const { return interaction_; }
  /// a0, m: the intermolecular distance (van der Waals cutoff), where hertz and dmt contact begins.
  double contact_gap() const { return params_.interaction.van_der_waals.cutoff_distance; }
  /// d_f, m: a tip not in contact makes contact below this gap (a0 for hertz and dmt).
  double formation_gap() const { return formation_gap_; }
  /// d_r, m (≥ d_f): a tip in contact stays on the contact law below this gap (the end of the JKR/M–D neck).
  double release_gap() const { return release_gap_; }
  /// δ_s, m (≥ 0): the indentation at d_f (0 unless the van der Waals attraction at a0 is weaker than F_c(0)).
  double formation_indentation() const { return formation_indentation_; }
  /// δ(d), m: the contact law's indentation at a gap (a0 − d for hertz and dmt, d_f + δ_s − d otherwise).
  double CalcIndentation(double gap) const { return indentation_origin_ - gap; }
  /// F_vdW(a0), N (≤ 0 for A > 0): the saturated van der Waals force in hertz/dmt contact.
  double saturated_van_der_waals_force() const { return saturated_van_der_waals_; }
  /// Load-controlled pull-off force of the contact law alone, N (≤ 0), and of van der Waals alone for hertz.
  double adhesion_pull_off_force() const;

  /// The next neck state (see nanophysics/capillary.h). Never throws.
  nanophysics::CapillaryNeckState UpdateNeck(nanophysics::CapillaryNeckState state, double gap,
                                             double gap_rate) const noexcept {
    return interaction_.UpdateNeck(state, gap, gap_rate);
  }
  /// The next contact-branch state at `gap`: contact is made below d_f and kept below d_r. Never throws.
  bool UpdateContactBranch(bool in_contact, double gap) const noexcept {
    return gap < (in_contact ? release_gap_ : formation_gap_);
  }

  /// Every term at (gap, gap_rate) for the given neck and contact-branch states. Never throws or allocates.
  template <typename T>
  TipSampleForces<T> CalcForces(bool neck_formed, bool in_contact, const T& gap, const T& gap_rate) const {
    const nanophysics::InteractionForces<T> longrange = interaction_.CalcForces<T>(neck_formed, gap, gap_rate);
    TipSampleForces<T> forces;
    forces.van_der_waals = longrange.van_der_waals;
    forces.capillary = longrange.capillary;
    forces.electrostatic = longrange.electrostatic;
    forces.double_layer = longrange.double_layer;
    forces.viscous = longrange.viscous;
    if (!(gap < (in_contact ? release_gap_ : formation_gap_))) return forces;
    if (!matched_) {
      forces.contact = CalcContactForceAtGap<T>(params_.contact, gap, contact_gap());
      forces.contact.force -= T(contact_offset_);
      return forces;
    }
    forces.van_der_waals = {T(contact_offset_), T(0.0)};
    const ContactSolution<T> s = CalcContact<T>(params_.contact, T(indentation_origin_) - gap);
    // Rounding can put δ a hair below δ_min next to d_r: the branch then ends at its last force.
    forces.contact = s.in_contact ? common::ForceGradient<T>{s.force - contact_offset_, -s.stiffness}
                                  : common::ForceGradient<T>{T(release_force_ - contact_offset_), T(0.0)};
    return forces;
  }

 private:
  TipSampleContactParams params_;
  nanophysics::TipSampleInteraction interaction_;
  double saturated_van_der_waals_ = 0.0;
  bool matched_ = false;              // jkr and maugis_dugdale: joined to van der Waals at d_f
  double contact_offset_ = 0.0;       // F_vdW(d_f) for dmt/jkr/maugis_dugdale, 0 for hertz
  double formation_gap_ = 0.0;        // d_f
  double formation_indentation_ = 0.0;  // δ_s
  double indentation_origin_ = 0.0;   // d_f + δ_s, so that δ = indentation_origin_ − d
  double release_gap_ = 0.0;          // d_r
  double release_force_ = 0.0;        // F_c at the end of the branch, N
};

}  // namespace nanoteleop::contact
