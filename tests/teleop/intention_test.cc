#include "teleop/intention.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/validation.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::teleop {
namespace {

using Eigen::Vector3d;

TEST(IntentionTest, MinimumJerkBoundaryConditions) {
  // Exact polynomial values at τ = 0, 1 (integer coefficients: exact in binary).
  const MinimumJerkProfile a = CalcMinimumJerk(0.0);
  EXPECT_EQ(a.s, 0.0);
  EXPECT_EQ(a.ds, 0.0);
  EXPECT_EQ(a.dds, 0.0);
  const MinimumJerkProfile b = CalcMinimumJerk(1.0);
  EXPECT_EQ(b.s, 1.0);
  EXPECT_EQ(b.ds, 0.0);
  EXPECT_EQ(b.dds, 0.0);
  // Symmetry s(½) = ½ and peak velocity 15/8.
  EXPECT_DOUBLE_EQ(CalcMinimumJerk(0.5).s, 0.5);
  EXPECT_DOUBLE_EQ(CalcMinimumJerk(0.5).ds, 1.875);
}

TEST(IntentionTest, DerivativesMatchCentralDifferences) {
  IntentionScript script(Vector3d(0.0, 0.0, 0.01));
  script.Approach(Vector3d(0.02, -0.01, 0.0), 0.8).Hold(0.3).Retract(Vector3d(0.0, 0.0, 0.02), 1.1);
  const double h = 1e-5;
  for (double t = 0.01; t < script.duration(); t += 0.0137) {
    const IntentionSample s = script.Sample(t);
    const Vector3d v_fd = (script.Sample(t + h).position - script.Sample(t - h).position) / (2 * h);
    const Vector3d a_fd = (script.Sample(t + h).velocity - script.Sample(t - h).velocity) / (2 * h);
    // Truncation h²/6·|x'''| ≤ 1e-10/6·(60·0.022 m/0.8³) ≈ 4e-11; rounding ulp(0.02)/h ≈ 3.5e-13: 1e-9 is safe
    // and also covers windows straddling a boundary (the profile is C² there, jerk jumps: O(h) in a_fd → 2e-3·h).
    EXPECT_NEAR((s.velocity - v_fd).norm(), 0.0, 1e-9) << t;
    EXPECT_NEAR((s.acceleration - a_fd).norm(), 0.0, 1e-6) << t;
  }
}

TEST(IntentionTest, SegmentBoundariesAreRestPoints) {
  IntentionScript script(Vector3d::Zero());
  const std::vector<Vector3d> waypoints = {Vector3d(0.01, 0, 0), Vector3d(0.01, 0.01, 0), Vector3d(0, 0, 0.005)};
  script.FollowPath(waypoints, {0.5, 0.25, 1.0});
  EXPECT_EQ(script.segment_count(), 3);
  double t = 0.0;
  const double durations[] = {0.5, 0.25, 1.0};
  for (int i = 0; i < 3; ++i) {
    t += durations[i];
    for (double side : {-1e-12, 0.0}) {
      const IntentionSample s = script.Sample(t + side);
      // At the boundary: position = waypoint, velocity = acceleration = 0 (to O(ε·|Δx|/D) just before it).
      EXPECT_NEAR((s.position - waypoints[i]).norm(), 0.0, 1e-14);
      EXPECT_NEAR(s.velocity.norm(), 0.0, 1e-12);
      EXPECT_NEAR(s.acceleration.norm(), 0.0, 1e-9);
    }
  }
  EXPECT_TRUE(script.Sample(2.0).finished);
  EXPECT_EQ(script.Sample(2.0).position, waypoints[2]);
  EXPECT_FALSE(script.Sample(1.0).finished);
  EXPECT_EQ(script.Sample(-1.0).position, Vector3d::Zero());
  EXPECT_EQ(script.Sample(-1.0).segment, -1);
}

TEST(IntentionTest, PressGoesBeyondContactByForceOverStiffness) {
  const Vector3d contact(0.0, 0.0, -0.005);
  IntentionScript script(Vector3d(0.0, 0.0, 0.01));
  // 20 N/m felt (docs/models.md §9.5) and 0.5 N target: 25 mm beyond the contact, toward the sample (−z).
  script.Approach(contact, 1.0).Press(contact, 0.5, 20.0, 0.5).Hold(1.0).Retract(Vector3d(0, 0, 0.01), 1.0);
  EXPECT_NEAR(script.Sample(1.5).position.z(), -0.005 - 0.025, 1e-15);
  EXPECT_EQ(script.Sample(1.5).kind, IntentionSegmentKind::kHold);
  EXPECT_NEAR(script.Sample(1.25).intended_force, 0.25, 1e-15);  // s(½) = ½
  EXPECT_EQ(script.Sample(1.25).kind, IntentionSegmentKind::kPress);
  EXPECT_EQ(script.Sample(2.0).intended_force, 0.5);
  EXPECT_EQ(script.Sample(3.5).intended_force, 0.0);
  EXPECT_DOUBLE_EQ(script.duration(), 3.5);
}

// A quadratic x(t) = a + b·t + c·t² sampled at uneven times: the three-point tangents are exact for it, so the
// Hermite spline reproduces position, velocity and acceleration exactly (to rounding, 1e-12 relative) on every
// interval but the two end ones, whose one-sided tangents are not exact.
TEST(IntentionTest, SampledTrajectoryReproducesAQuadraticAwayFromItsEnds) {
  const Vector3d a(0.01, -0.02, 0.03), b(0.004, 0.002, -0.006), c(-0.003, 0.001, 0.002);
  const auto x = [&](double t) { return Vector3d(a + b * t + c * t * t); };
  const std::vector<double> times = {0.0, 0.13, 0.2, 0.41, 0.5, 0.77, 0.9, 1.3};
  std::vector<Vector3d> positions;
  for (double t : times) positions.push_back(x(t));
  IntentionScript script(a);
  script.Hold(0.25).FollowSamples(times, positions);
  EXPECT_DOUBLE_EQ(script.duration(), 1.55);
  for (double t = 0.13; t <= 0.9; t += 0.01) {  // the inner intervals [0.13, 0.9] of the trajectory
    const IntentionSample sample = script.Sample(0.25 + t);
    EXPECT_EQ(sample.kind, IntentionSegmentKind::kSampled);
    EXPECT_LT((sample.position - x(t)).norm(), 1e-12 * x(t).norm()) << t;
    EXPECT_LT((sample.velocity - (b + 2.0 * c * t)).norm(), 1e-11) << t;
    EXPECT_LT((sample.acceleration - 2.0 * c).norm(), 1e-9) << t;
    EXPECT_EQ(sample.intended_force, 0.0);
  }
  // Every sample is passed through, and the velocity is continuous across each (left and right limits agree).
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_LT((script.Sample(0.25 + times[i]).position - positions[i]).norm(), 1e-15) << i;
  }
  for (std::size_t i = 1; i + 1 < times.size(); ++i) {
    const double t = 0.25 + times[i];
    EXPECT_LT((script.Sample(t - 1e-9).velocity - script.Sample(t + 1e-9).velocity).norm(), 1e-9) << i;
  }
  const IntentionSample after = script.Sample(2.0);
  EXPECT_TRUE(after.finished);
  EXPECT_EQ(after.position, positions.back());
}

TEST(IntentionTest, SampledTrajectoryRefusesWhatItCannotFollow) {
  IntentionScript script(Vector3d(0.0, 0.0, 0.03));
  const std::vector<Vector3d> two = {Vector3d(0.0, 0.0, 0.03), Vector3d(0.0, 0.0, 0.02)};
  const auto refusal = [&](const std::vector<double>& times, const std::vector<Vector3d>& positions) {
    try {
      IntentionScript(Vector3d(0.0, 0.0, 0.03)).FollowSamples(times, positions);
    } catch (const common::ValidationError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_EQ(refusal({0.0, 0.0}, two), "intention.samples.times[1] (0 s) must be > the previous time (increasing)");
  EXPECT_EQ(refusal({0.1, 0.2}, two), "intention.samples.times[0] (100 ms) must be == 0 (relative to the segment start)");
  EXPECT_NE(refusal({0.0, 1.0}, {Vector3d(0.0, 0.0, 0.02), Vector3d::Zero()}).find("the trajectory starts where"),
            std::string::npos);
  EXPECT_NO_THROW(script.FollowSamples({0.0, 1.0}, two));
}

TEST(IntentionTest, SampleDoesNotAllocate) {
  IntentionScript script(Vector3d::Zero());
  for (int i = 0; i < 50; ++i) script.Approach(Vector3d(0.001 * i, 0, 0), 0.1);
  double sum = 0.0;
  const long before = testing::g_allocation_count.load();
  for (int k = 0; k < 6000; ++k) sum += script.Sample(1e-3 * k).position.x();
  EXPECT_EQ(testing::g_allocation_count.load(), before);
  EXPECT_GT(sum, 0.0);
}

TEST(IntentionTest, Validation) {
  IntentionScript script(Vector3d::Zero());
  try {
    script.Approach(Vector3d::Zero(), 0.0);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "intention.duration (0 s) must be > 0");
  }
  EXPECT_THROW(script.Press(Vector3d::Zero(), 1.0, 0.0, 1.0), common::ValidationError);
  EXPECT_THROW(script.FollowPath({Vector3d::Zero()}, {}), common::ValidationError);
  EXPECT_THROW(script.Press(Vector3d::Zero(), 1.0, 1.0, 1.0, Vector3d::Zero()), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
