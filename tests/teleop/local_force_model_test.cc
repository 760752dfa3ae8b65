// teleop/local_force_model.h: the exponentially forgotten least-squares fit of f ≈ f_0 + G·(p − p_0) against closed
// forms (docs/models.md §10.7): a linear spring gives its stiffness, a constant force a zero gradient, the clamp
// at ±G_max, the fallback of a stage at rest, and the forgetting factor.
#include "teleop/local_force_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"

namespace nanoteleop::teleop {
namespace {

constexpr double kKc = 0.2;  // N/m, the §12 contact lever

LocalForceModelParams Params() {
  LocalForceModelParams p;
  p.update_period_s = 1e-3;
  p.time_constant_s = 20e-3;
  p.min_position_spread_m = 1e-11;
  p.max_gradient = Eigen::Vector3d::Constant(kKc);
  return p;
}

// A stage ramping down by `step` per sample from `p_start` (z only; x, y at rest) into a linear spring environment
// f = f_c + k·(p − p_c), fed `n` samples.
LocalForceModelState FitRamp(const LocalForceModelEstimator& estimator, double k, int n, double step = -2e-12) {
  const double p_c = 4e-9;
  const double f_c = 1e-9;
  const auto sample = [&](int i) {
    const Eigen::Vector3d p(1e-6, -2e-6, p_c + step * i);
    return std::pair{p, Eigen::Vector3d(0.0, 0.0, f_c + k * (p.z() - p_c))};
  };
  LocalForceModelState state = estimator.MakeState(sample(0).first, sample(0).second);
  for (int i = 1; i < n; ++i) estimator.Update(sample(i).first, sample(i).second, &state);
  return state;
}

TEST(LocalForceModelTest, ALinearSpringGivesItsStiffnessAndTheModelReproducesTheForce) {
  const LocalForceModelEstimator estimator(Params());
  const double k = -0.15;  // N/m: a repulsive contact, G_z < 0 in the AFM convention (stiffness 0.15 N/m)
  const LocalForceModelState state = FitRamp(estimator, k, 200);
  // Exact data on a line: G = C_pf/C_pp = k. The co-moments are built from deviations of 2 pm steps over a 4 nm
  // position (relative spread 5e-4): rounding of ~ε·|p|/spread = 4e-13 relative; tolerance 1e-9 relative.
  EXPECT_NEAR(state.model.gradient.z(), k, 1e-9 * std::abs(k));
  // The line through the weighted means evaluates to the spring's force anywhere, e.g. 1 nm below the last sample.
  const double p_eval = 4e-9 - 2e-12 * 199 - 1e-9;
  const double expected = 1e-9 + k * (p_eval - 4e-9);
  EXPECT_NEAR(state.model.Evaluate(Eigen::Vector3d(0, 0, p_eval)).z(), expected, 1e-9 * std::abs(expected));
  // The anchor is the weighted mean of the positions: inside the span of the samples.
  EXPECT_LT(state.model.anchor.z(), 4e-9);
  EXPECT_GT(state.model.anchor.z(), 4e-9 - 2e-12 * 199);
  // x and y never moved: their G stays 0 and their anchor is the newest sample.
  EXPECT_EQ(state.model.gradient.x(), 0.0);
  EXPECT_EQ(state.model.anchor.x(), 1e-6);
}

TEST(LocalForceModelTest, AConstantForceGivesZeroGradientAndTheForceAsOffset) {
  const LocalForceModelEstimator estimator(Params());
  const LocalForceModelState state = FitRamp(estimator, 0.0, 100);
  EXPECT_EQ(state.model.gradient.z(), 0.0);  // C_pf = Σ(p − p̄)·(F − F) = 0 exactly
  EXPECT_EQ(state.model.force_offset.z(), 1e-9);
}

TEST(LocalForceModelTest, TheGradientIsClampedAtTheLeverStiffnessOnBothSides) {
  const LocalForceModelEstimator estimator(Params());
  EXPECT_EQ(FitRamp(estimator, -5.0, 50).model.gradient.z(), -kKc);  // stiffer than the lever
  EXPECT_EQ(FitRamp(estimator, +3.0, 50).model.gradient.z(), +kKc);  // the softening branch before a jump-in
  EXPECT_NEAR(FitRamp(estimator, -0.19, 50).model.gradient.z(), -0.19, 1e-9);  // inside: untouched
  // A zero bound: the axis is its offset only.
  LocalForceModelParams offset_only = Params();
  offset_only.max_gradient.z() = 0.0;
  const LocalForceModelState state = FitRamp(LocalForceModelEstimator(offset_only), -0.1, 50);
  EXPECT_EQ(state.model.gradient.z(), 0.0);
  EXPECT_EQ(std::signbit(state.model.gradient.z()), false);
}

TEST(LocalForceModelTest, AStageAtRestHoldsTheGradientAndAnchorsAtTheNewestSample) {
  const LocalForceModelEstimator estimator(Params());
  LocalForceModelState state = FitRamp(estimator, -0.1, 100);
  ASSERT_NEAR(state.model.gradient.z(), -0.1, 1e-9);
  // The stage stops at its last sample (on the line: the fit keeps G) until the weighted spread has decayed below
  // 10 pm (C_pp decays as λ^n from (τ/h·2 pm)², W tends to 1/(1 − λ): after 400 samples ~1e-30 m²).
  const Eigen::Vector3d rest(1e-6, -2e-6, 4e-9 - 2e-12 * 99);
  const double f_rest = 1e-9 + 0.1 * 2e-12 * 99;  // f_c + k·(p − p_c) at the last sample
  for (int i = 0; i < 400; ++i) estimator.Update(rest, Eigen::Vector3d(0, 0, f_rest), &state);
  EXPECT_LT(state.c_pp.z() / state.weight, 1e-22);
  const double held = state.model.gradient.z();
  EXPECT_NEAR(held, -0.1, 1e-9);
  // The force drifts at rest (creep, a particle): G is held exactly, the model is the newest sample.
  for (int i = 1; i <= 50; ++i) estimator.Update(rest, Eigen::Vector3d(0, 0, f_rest + 1e-12 * i), &state);
  EXPECT_EQ(state.model.gradient.z(), held);
  EXPECT_EQ(state.model.force_offset.z(), f_rest + 1e-12 * 50);
  EXPECT_EQ(state.model.anchor.z(), rest.z());
}

TEST(LocalForceModelTest, TheFirstSampleAloneIsAnOffsetAndNonFiniteSamplesAreIgnored) {
  const LocalForceModelEstimator estimator(Params());
  LocalForceModelState state = estimator.MakeState(Eigen::Vector3d(0, 0, 5e-9), Eigen::Vector3d(0, 0, -1e-11));
  EXPECT_EQ(state.model.gradient, Eigen::Vector3d::Zero());
  EXPECT_EQ(state.model.force_offset.z(), -1e-11);
  EXPECT_EQ(state.model.anchor.z(), 5e-9);
  const LocalForceModelState before = state;
  estimator.Update(Eigen::Vector3d(0, 0, std::numeric_limits<double>::quiet_NaN()), Eigen::Vector3d::Zero(), &state);
  EXPECT_EQ(state.weight, before.weight);
  EXPECT_EQ(state.model.force_offset, before.model.force_offset);
}

TEST(LocalForceModelTest, ForgettingFactorIsExpOfMinusPeriodOverTimeConstant) {
  const LocalForceModelEstimator estimator(Params());
  EXPECT_DOUBLE_EQ(estimator.forgetting_factor(), std::exp(-1e-3 / 20e-3));
  // The weight tends to 1/(1 − λ), the window's effective number of samples (20.5 here).
  const LocalForceModelState state = FitRamp(estimator, -0.1, 2000);
  EXPECT_NEAR(state.weight, 1.0 / (1.0 - estimator.forgetting_factor()), 1e-9);
}

TEST(LocalForceModelTest, RefusesBadParamsNamingTheField) {
  LocalForceModelParams p = Params();
  p.time_constant_s = 0.0;
  try {
    LocalForceModelEstimator estimator(p);
    FAIL() << "accepted";
  } catch (const common::ValidationError& error) {
    EXPECT_EQ(std::string(error.what()), "LocalForceModelParams.time_constant_s (0 s) must be > 0");
  }
  p = Params();
  p.max_gradient.z() = -1.0;
  EXPECT_THROW(LocalForceModelEstimator{p}, common::ValidationError);
}

TEST(LocalForceModelTest, ForceFeedbackSourceNamesRoundTrip) {
  for (const ForceFeedbackSource source : {ForceFeedbackSource::kMeasured, ForceFeedbackSource::kLocalModel}) {
    EXPECT_EQ(ParseForceFeedbackSource(ForceFeedbackSourceName(source)), source);
  }
  try {
    ParseForceFeedbackSource("model", "controller.force_feedback");
    FAIL() << "accepted";
  } catch (const common::ValidationError& error) {
    EXPECT_EQ(std::string(error.what()), "controller.force_feedback (\"model\") must be one of measured, local_model");
  }
}

}  // namespace
}  // namespace nanoteleop::teleop
