#include "teleop/local_force_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::teleop {

namespace {

constexpr common::NameTable<ForceFeedbackSource, 2> kForceFeedbackSourceNames = {{
    {ForceFeedbackSource::kMeasured, "measured"},
    {ForceFeedbackSource::kLocalModel, "local_model"},
}};

}  // namespace

std::string_view ForceFeedbackSourceName(ForceFeedbackSource source) noexcept {
  return common::NameOf(kForceFeedbackSourceNames, source);
}

ForceFeedbackSource ParseForceFeedbackSource(std::string_view name, std::string_view what) {
  return common::ParseName(kForceFeedbackSourceNames, what, name);
}

void LocalForceModelParams::ValidateOrThrow() const {
  const common::Validator v("LocalForceModelParams");
  v.Positive("update_period_s", update_period_s, "s");
  v.Positive("time_constant_s", time_constant_s, "s");
  v.Positive("min_position_spread_m", min_position_spread_m, "m");
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) v.NonNegative(std::string("max_gradient.") + kAxes[i], max_gradient[i], "N/m");
}

LocalForceModelEstimator::LocalForceModelEstimator(const LocalForceModelParams& params)
    : params_((params.ValidateOrThrow(), params)), lambda_(std::exp(-params.update_period_s / params.time_constant_s)) {}

LocalForceModelState LocalForceModelEstimator::MakeState(const Eigen::Vector3d& p,
                                                         const Eigen::Vector3d& f) const noexcept {
  LocalForceModelState state;
  state.weight = 1.0;
  state.mean_p = p;
  state.mean_f = f;
  state.model.force_offset = f;
  state.model.anchor = p;
  return state;
}

void LocalForceModelEstimator::Update(const Eigen::Vector3d& p, const Eigen::Vector3d& f,
                                      LocalForceModelState* state) const noexcept {
  if (!p.allFinite() || !f.allFinite()) return;
  LocalForceModelState& s = *state;
  s.weight = lambda_ * s.weight + 1.0;
  const Eigen::Vector3d dp = p - s.mean_p;
  const Eigen::Vector3d df = f - s.mean_f;
  s.mean_p += dp / s.weight;
  s.mean_f += df / s.weight;
  s.c_pp = lambda_ * s.c_pp + dp.cwiseProduct(p - s.mean_p);
  s.c_pf = lambda_ * s.c_pf + dp.cwiseProduct(f - s.mean_f);
  const double min_c_pp = s.weight * params_.min_position_spread_m * params_.min_position_spread_m;
  LocalForceModel& model = s.model;
  for (int i = 0; i < 3; ++i) {
    if (s.c_pp[i] < min_c_pp) {
      // The stage does not move along this axis: G held, the model anchored at the newest sample.
      model.force_offset[i] = f[i];
      model.anchor[i] = p[i];
      continue;
    }
    const double bound = params_.max_gradient[i];
    model.gradient[i] = bound > 0.0 ? std::clamp(s.c_pf[i] / s.c_pp[i], -bound, bound) : 0.0;
    model.force_offset[i] = s.mean_f[i];
    model.anchor[i] = s.mean_p[i];
  }
}

}  // namespace nanoteleop::teleop
