#include "teleop/thermal_force_limit.h"

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::teleop {
namespace {

using Eigen::Vector3d;

constexpr double kTimeStep = 1e-3;

ThermalForceLimitParams FastMotors() {
  ThermalForceLimitParams params;
  params.peak_force = 3.0;
  params.continuous_force = 0.9;
  params.time_constant = 0.5;  // s: short, so the tests run a few time constants in a few thousand ticks
  return params;
}

std::unique_ptr<MasterDevice> Device(const HapticDevice3Params& params) {
  return std::make_unique<CartesianMasterDevice>(params, kTimeStep, Vector3d::Zero());
}

// A held force gives the first-order step response θ(t) = (F/F_cont)²·(1 − e^(−t/τ)); the exact per-tick update
// reproduces it to rounding (1e-12 relative over 2000 ticks).
TEST(ThermalForceLimitTest, HeldForceFollowsTheFirstOrderClosedForm) {
  const ThermalForceLimit limit(FastMotors(), kTimeStep);
  ThermalForceLimitState state = limit.MakeState();
  const Vector3d force(0.3, -0.4, 0.0);  // |F| = 0.5 N, below the ramp for ever: (0.5/0.9)² = 0.309 < 0.7
  for (int k = 1; k <= 2000; ++k) {
    limit.Heat(force, &state);
    const double expected = std::pow(0.5 / 0.9, 2) * -std::expm1(-k * kTimeStep / 0.5);
    ASSERT_NEAR(state.load, expected, 1e-12 * expected) << k;
  }
  EXPECT_EQ(state.force_limit, 3.0);
  EXPECT_EQ(state.derated_ticks, 0u);
}

// The clamp is the stated piecewise-linear law of θ.
TEST(ThermalForceLimitTest, ClampFallsLinearlyFromPeakToContinuousBetweenSeventyPercentAndTheRating) {
  const ThermalForceLimit limit(FastMotors(), kTimeStep);
  EXPECT_EQ(limit.ForceLimit(0.0), 3.0);
  EXPECT_EQ(limit.ForceLimit(0.7), 3.0);
  EXPECT_NEAR(limit.ForceLimit(0.85), 3.0 - 2.1 * 0.5, 1e-15);
  EXPECT_EQ(limit.ForceLimit(1.0), 0.9);
  EXPECT_EQ(limit.ForceLimit(5.0), 0.9);
}

// Commanding 3 N for ever: the clamp starts to fall when θ crosses 0.7, at t_on = −τ·ln(1 − 0.7·(F_c/F)²), and the
// applied force settles at the continuous rating with θ → 1 from below (never above: the clamp reaches F_cont
// exactly where the load's target (F_lim/F_cont)² reaches 1).
TEST(ThermalForceLimitTest, SustainedPeakCommandSettlesAtTheContinuousRating) {
  HapticDevice3Params device;
  device.max_force = 3.0;
  device.encoder_resolution = 0.0;
  ThermallyLimitedMasterDevice limited(Device(device), FastMotors(), kTimeStep);
  const Vector3d command(0.0, 0.0, 5.0);  // above the peak: the device clamps it to 3 N while the motors are cool
  const double t_on = -0.5 * std::log(1.0 - 0.7 * std::pow(0.9 / 3.0, 2));
  int first_derated_tick = -1;
  double max_load = 0.0;
  for (int k = 0; k < 10000; ++k) {  // 20 τ
    // Hold the handle still so the end stops never matter: the hand pushes against the actuator.
    const Vector3d hand = -limited.handle().f_a_M - 0.5 * limited.handle().v_MH;
    const MasterDeviceStatus status = limited.Step(hand, command);
    ASSERT_TRUE(status.force_saturated) << k;  // saturated by the device, then derated
    if (first_derated_tick < 0 && limited.handle().f_a_M.norm() < 3.0 - 1e-12) first_derated_tick = k;
    max_load = std::max(max_load, limited.thermal_state().load);
  }
  // The load after tick k is booked before tick k + 1 uses the clamp: the first lowered command is one tick after
  // the crossing (tolerance: the crossing tick ± 1).
  EXPECT_NEAR(first_derated_tick * kTimeStep, t_on, 2.0 * kTimeStep);
  EXPECT_NEAR(limited.handle().f_a_M.norm(), 0.9, 1e-6);
  EXPECT_NEAR(limited.thermal_state().load, 1.0, 1e-6);
  EXPECT_LE(max_load, 1.0 + 1e-12);
  EXPECT_GT(limited.thermal_state().derated_ticks, 9000u);
}

// Cool motors change nothing: a run that stays below the ramp is bit-identical to the bare device, per-axis
// saturation included (the thermal clamp works on the norm only once derated).
TEST(ThermalForceLimitTest, CoolMotorsLeaveTheDeviceBitIdentical) {
  HapticDevice3Params device;
  device.saturate_by_norm = false;
  ThermalForceLimitParams slow = FastMotors();
  slow.time_constant = 1e4;
  ThermallyLimitedMasterDevice limited(Device(device), slow, kTimeStep);
  std::unique_ptr<MasterDevice> bare = Device(device);
  for (int k = 0; k < 500; ++k) {
    const Vector3d command(4.0 * std::sin(0.0628 * k), 2.9, 1.0);  // per axis past 3 N, norm above 3 N
    const Vector3d hand(0.2 * std::sin(0.03 * k), 0.1, -0.15);
    const MasterDeviceStatus a = limited.Step(hand, command);
    const MasterDeviceStatus b = bare->Step(hand, command);
    ASSERT_EQ(a.code, b.code) << k;
    ASSERT_EQ(a.force_saturated, b.force_saturated) << k;
    ASSERT_EQ(limited.handle().p_MH, bare->handle().p_MH) << k;
    ASSERT_EQ(limited.handle().f_a_M, bare->handle().f_a_M) << k;
  }
  EXPECT_EQ(limited.thermal_state().derated_ticks, 0u);
  EXPECT_GT(limited.thermal_state().max_load, 0.0);
}

TEST(ThermalForceLimitTest, StepDoesNotAllocate) {
  ThermallyLimitedMasterDevice limited(Device(HapticDevice3Params{}), FastMotors(), kTimeStep);
  const long before = testing::g_allocation_count.load();
  for (int k = 0; k < 3000; ++k) limited.Step(Vector3d::Zero(), Vector3d(0.0, 0.0, 3.0));
  EXPECT_EQ(testing::g_allocation_count.load(), before);
  EXPECT_GT(limited.thermal_state().derated_ticks, 0u);
}

std::string Refusal(const ThermalForceLimitParams& params) {
  try {
    params.ValidateOrThrow();
  } catch (const common::ValidationError& e) {
    return e.what();
  }
  return "";
}

TEST(ThermalForceLimitTest, RefusesRatingsThatContradictEachOther) {
  ThermalForceLimitParams p = FastMotors();
  p.continuous_force = 5.0;
  EXPECT_EQ(Refusal(p), "thermal_force_limit.continuous_force (5 N) must be <= peak_force (3 N)");
  p = FastMotors();
  p.time_constant = 0.0;
  EXPECT_NE(Refusal(p).find("thermal_force_limit.time_constant (0 s) must be > 0"), std::string::npos) << Refusal(p);
  p = FastMotors();
  p.derating_start = 1.0;
  EXPECT_NE(Refusal(p).find("thermal_force_limit.derating_start (1)"), std::string::npos) << Refusal(p);
}

}  // namespace
}  // namespace nanoteleop::teleop
