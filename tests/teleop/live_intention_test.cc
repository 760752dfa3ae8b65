#include "teleop/live_intention.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace nanoteleop::teleop {
namespace {

constexpr double kT = 1e-3;  // s, the loop period

LiveIntentionParams Params() {
  LiveIntentionParams params;
  params.move_speed = 10e-3;
  params.push_speed = 1e-3;
  params.press_speed = 2e-3;
  params.press_force = 0.4;
  params.lift_distance = 3e-3;
  return params;
}

TEST(LiveIntentionTest, StartsAtRestAtTheStart) {
  const Eigen::Vector3d start(0.0, 0.0, 5e-3);
  LiveIntention intention(Params(), start, kT);
  const IntentionSample& s = intention.Step(0.0);
  EXPECT_EQ(s.position, start);
  EXPECT_EQ(s.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.intended_force, 0.0);
  EXPECT_FALSE(s.finished);
}

TEST(LiveIntentionTest, MoveReachesTheGoalAtTheMoveSpeedWithoutOvershoot) {
  LiveIntention intention(Params(), Eigen::Vector3d::Zero(), kT);
  intention.Move(Eigen::Vector3d(1e-3, 0.0, 0.0));
  // 1 mm at 10 mm/s: 10 µm per tick, exactly 100 ticks.
  for (int n = 1; n <= 99; ++n) {
    const IntentionSample& s = intention.Step(0.0);
    ASSERT_NEAR(s.position.x(), n * 10e-6, 1e-15) << n;
    ASSERT_NEAR(s.velocity.x(), 10e-3, 1e-12) << n;
  }
  EXPECT_NEAR(intention.Step(0.0).position.x(), 1e-3, 1e-15);
  const IntentionSample& rest = intention.Step(0.0);
  EXPECT_EQ(rest.position.x(), 1e-3);
  EXPECT_EQ(rest.velocity, Eigen::Vector3d::Zero());
}

TEST(LiveIntentionTest, StepsAddUpAndPushIsSlower) {
  LiveIntention intention(Params(), Eigen::Vector3d::Zero(), kT);
  intention.Move(Eigen::Vector3d(0.0, 1e-3, 0.0));
  intention.Move(Eigen::Vector3d(0.0, 1e-3, 0.0));
  EXPECT_EQ(intention.goal().y(), 2e-3);
  intention.Push(Eigen::Vector3d(1e-3, 0.0, 0.0));
  EXPECT_EQ(intention.mode(), LiveIntentionMode::kPush);
  const double before = intention.sample().position.norm();
  const double after = intention.Step(0.0).position.norm();
  EXPECT_NEAR(after - before, 1e-6, 1e-15);  // push_speed·T
}

TEST(LiveIntentionTest, PressGoesDownUntilTheFeltForceThenHolds) {
  LiveIntention intention(Params(), Eigen::Vector3d(0.0, 0.0, 5e-3), kT);
  intention.Press();
  EXPECT_EQ(intention.mode(), LiveIntentionMode::kPress);
  double z = 5e-3;
  for (int n = 0; n < 100; ++n) {
    const IntentionSample& s = intention.Step(0.1);  // below the press force: keep going down
    ASSERT_NEAR(s.position.z(), z - 2e-6, 1e-15);
    ASSERT_EQ(s.intended_force, 0.4);
    z = s.position.z();
  }
  const double reached = intention.Step(0.4).position.z();  // the force is reached: this tick holds
  EXPECT_EQ(reached, z);
  EXPECT_EQ(intention.Step(0.0).position.z(), z);  // and stays held when the force drops
  intention.Release();
  EXPECT_EQ(intention.mode(), LiveIntentionMode::kMove);
  EXPECT_NEAR(intention.goal().z(), z + 3e-3, 1e-15);
  EXPECT_EQ(intention.Step(0.0).intended_force, 0.0);
}

TEST(LiveIntentionTest, HoldStopsAndRecentreReturns) {
  const Eigen::Vector3d start(0.0, 0.0, 5e-3);
  LiveIntention intention(Params(), start, kT);
  intention.Move(Eigen::Vector3d(0.0, 0.0, -2e-3));
  for (int n = 0; n < 10; ++n) intention.Step(0.0);
  intention.Hold();
  const Eigen::Vector3d held = intention.sample().position;
  EXPECT_EQ(intention.Step(0.0).position, held);
  intention.Recentre();
  for (int n = 0; n < 1000; ++n) intention.Step(0.0);
  EXPECT_EQ(intention.sample().position, start);
}

TEST(LiveIntentionTest, TheGoalStaysInTheWorkspace) {
  LiveIntentionParams params = Params();
  params.workspace = scaling::WorkspaceBox::Centered(Eigen::Vector3d(0.01, 0.01, 0.01));
  LiveIntention intention(params, Eigen::Vector3d::Zero(), kT);
  intention.Move(Eigen::Vector3d(0.5, -0.5, 0.0));
  EXPECT_EQ(intention.goal(), Eigen::Vector3d(0.01, -0.01, 0.0));
  intention.Press();
  EXPECT_EQ(intention.goal().z(), -0.01);
}

TEST(LiveIntentionTest, RefusesBadParameters) {
  LiveIntentionParams params = Params();
  params.press_speed = 0.0;
  try {
    LiveIntention intention(params, Eigen::Vector3d::Zero(), kT);
    FAIL() << "accepted";
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "live_intention.press_speed (0 m/s) must be > 0");
  }
  EXPECT_THROW(LiveIntention(Params(), Eigen::Vector3d(1.0, 0.0, 0.0), kT), common::ValidationError);
  EXPECT_THROW(LiveIntention(Params(), Eigen::Vector3d::Zero(), 0.0), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
