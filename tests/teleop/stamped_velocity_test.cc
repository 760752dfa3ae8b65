#include "teleop/stamped_velocity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/physical_constants.h"

namespace nanoteleop::teleop {
namespace {

// One step: v̂ = a·v_raw with a = 1 − e^(−2π·f_c·Δt); tolerance a few ulps of the closed form.
TEST(StampedVelocityTest, OneStepIsTheFilteredBackwardDifference) {
  StampedVelocityEstimator estimator(50.0);
  EXPECT_EQ(estimator.Update(1.0, Eigen::Vector3d(0.0, 1.0, 2.0)), Eigen::Vector3d::Zero());  // first: v̂ = 0
  const Eigen::Vector3d v = estimator.Update(1.004, Eigen::Vector3d(0.001, 1.0, 1.998));
  const double a = 1.0 - std::exp(-2.0 * common::kPi * 50.0 * 0.004);
  EXPECT_NEAR(v.x(), a * 0.25, 1e-14);
  EXPECT_EQ(v.y(), 0.0);
  EXPECT_NEAR(v.z(), -a * 0.5, 1e-14);
}

// Uneven intervals at a constant speed: every raw difference is the speed, so v̂ → speed whatever the spacing; a
// repeated or earlier stamp changes nothing but the reference; Reset starts again from 0.
TEST(StampedVelocityTest, UnevenStampsConvergeAndBadStampsAreSkipped) {
  StampedVelocityEstimator estimator(20.0);
  const double speed = 0.03;
  double t = 0.0;
  for (int k = 0; k < 200; ++k) {
    t += (k % 3 == 0) ? 0.001 : 0.013;
    estimator.Update(t, Eigen::Vector3d(speed * t, 0.0, 0.0));
  }
  EXPECT_NEAR(estimator.velocity().x(), speed, 1e-12);
  const Eigen::Vector3d held = estimator.velocity();
  EXPECT_EQ(estimator.Update(t, Eigen::Vector3d(5.0, 5.0, 5.0)), held);        // same stamp
  EXPECT_EQ(estimator.Update(t - 1.0, Eigen::Vector3d(speed * t, 0, 0)), held);  // earlier stamp
  estimator.Reset();
  EXPECT_EQ(estimator.velocity(), Eigen::Vector3d::Zero());
  EXPECT_EQ(estimator.Update(t + 1.0, Eigen::Vector3d(1.0, 1.0, 1.0)), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace nanoteleop::teleop
