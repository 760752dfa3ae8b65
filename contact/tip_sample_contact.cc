#include "contact/tip_sample_contact.h"

#include "common/validation.h"

namespace nanoteleop::contact {

void TipSampleContactParams::ValidateOrThrow() const {
  if (interaction.short_range != nanophysics::ShortRangeModel::kNone) {
    throw common::ValidationError(
        "tip_sample_contact.interaction.short_range must be none: the contact law supplies the repulsion");
  }
  interaction.ValidateOrThrow();
  contact.ValidateOrThrow();
}

namespace {

const TipSampleContactParams& Validated(const TipSampleContactParams& params) {
  params.ValidateOrThrow();
  return params;
}

/// Root of an increasing f on [lo, hi] with f(lo) ≤ 0 < f(hi), by bisection down to adjacent doubles.
template <typename F>
double BisectIncreasing(const F& f, double lo, double hi) {
  for (int iteration = 0; iteration < 2100; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  return lo;
}

// The largest gap searched for d_f: van der Waals at 1 mm is 0 to double precision for any tip.
constexpr double kMaxFormationGap = 1e-3;
// δ_min is taken this fraction of |δ_min| inside the branch (see the header).
constexpr double kBranchEndMargin = 1e-9;

}  // namespace

TipSampleContact::TipSampleContact(const TipSampleContactParams& params)
    : params_(Validated(params)), interaction_(params.interaction) {
  const double a0 = contact_gap();
  const nanophysics::VanDerWaalsParams& vdw = params_.interaction.van_der_waals;
  const auto van_der_waals = [&](double gap) { return nanophysics::CalcVanDerWaalsForce<double>(vdw, gap).force; };
  saturated_van_der_waals_ = van_der_waals(a0);
  formation_gap_ = release_gap_ = indentation_origin_ = a0;
  const ContactModel model = params_.contact.model;
  // JKR without adhesion is the Hertz law, and joins van der Waals as hertz does (F_vdW(a0) + Hertz).
  const bool adhesion_free_jkr = model == ContactModel::kJkr && !(params_.contact.work_of_adhesion > 0.0);
  matched_ = (model == ContactModel::kJkr && !adhesion_free_jkr) || model == ContactModel::kMaugisDugdale;
  if (!matched_) {
    contact_offset_ = model == ContactModel::kHertz || adhesion_free_jkr ? 0.0 : saturated_van_der_waals_;
    return;
  }
  const auto contact_force = [&](double indentation) { return CalcContact<double>(params_.contact, indentation); };
  const double touching_force = contact_force(0.0).force;  // F_c(0) < 0
  if (saturated_van_der_waals_ <= touching_force) {
    double hi = a0;
    while (van_der_waals(hi) <= touching_force && hi < kMaxFormationGap) hi *= 2.0;
    formation_gap_ = BisectIncreasing([&](double gap) { return van_der_waals(gap) - touching_force; }, a0, hi);
  } else {
    // F_c increases with δ ≥ 0 on the branch; its Hertz-like growth passes F_vdW(a0) ≤ 0 within a few radii.
    double hi = 1e-3 * params_.contact.effective_radius;
    while (contact_force(hi).force <= saturated_van_der_waals_ && hi < params_.contact.effective_radius) hi *= 2.0;
    formation_indentation_ =
        BisectIncreasing([&](double d) { return contact_force(d).force - saturated_van_der_waals_; }, 0.0, hi);
  }
  indentation_origin_ = formation_gap_ + formation_indentation_;
  const double branch_end = (1.0 - kBranchEndMargin) * CalcMinimumIndentation(params_.contact);
  release_gap_ = indentation_origin_ - branch_end;
  release_force_ = contact_force(branch_end).force;
  contact_offset_ = van_der_waals(formation_gap_);
}

double TipSampleContact::adhesion_pull_off_force() const {
  if (params_.contact.model == ContactModel::kHertz) return saturated_van_der_waals_;
  return CalcPullOffForce(params_.contact);
}

}  // namespace nanoteleop::contact
