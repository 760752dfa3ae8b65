#include "teleop/haptic_device.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/validation.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::teleop {
namespace {

HapticDeviceParams Ideal() {
  HapticDeviceParams p;  // docs/models.md §12: m 0.1 kg, b 0.5 N·s/m
  p.encoder_resolution = 0.0;
  p.travel_lower = -10.0;
  p.travel_upper = 10.0;
  return p;
}

TEST(HapticDeviceTest, ForceStepMatchesClosedForm) {
  const HapticDevice device(Ideal(), 1e-3);
  HapticDeviceState s = device.MakeState(0.0);
  const double F = 1.0, m = 0.1, b = 0.5, tau = m / b;
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_EQ(device.Step(0.4, 0.6, &s), DeviceStatus::kOk);
    const double t = k * 1e-3;
    // x(t) = (F/b)·(t − τ·(1 − e^(−t/τ))), v(t) = (F/b)·(1 − e^(−t/τ)): exact ZOH, so only rounding
    // accumulated over ≤ 1000 steps of |x| ≤ 2 m remains: 1000·few ulps ≈ 1e-12.
    EXPECT_NEAR(s.position, F / b * (t - tau * (-std::expm1(-t / tau))), 1e-12) << k;
    EXPECT_NEAR(s.velocity, F / b * (-std::expm1(-t / tau)), 1e-12) << k;
  }
  EXPECT_NEAR(s.velocity, 2.0, 2.0 * std::exp(-5.0) + 1e-12);  // ≈ F/b after 1 s = 5τ
}

TEST(HapticDeviceTest, ForceLimitSaturatesTheActuator) {
  const HapticDevice device(Ideal(), 1e-3);
  HapticDeviceState limited = device.MakeState(0.0);
  HapticDeviceState reference = device.MakeState(0.0);
  EXPECT_EQ(device.Step(0.0, -10.0, &limited), DeviceStatus::kForceSaturated);
  EXPECT_EQ(limited.actuator_force, -3.0);
  EXPECT_EQ(device.Step(0.0, -3.0, &reference), DeviceStatus::kOk);
  EXPECT_EQ(limited.position, reference.position);
  // The hand force is not limited.
  HapticDeviceState hand = device.MakeState(0.0);
  EXPECT_EQ(device.Step(10.0, 0.0, &hand), DeviceStatus::kOk);
}

TEST(HapticDeviceTest, EncoderQuantisationStep) {
  HapticDeviceParams p = Ideal();
  p.encoder_resolution = 55e-6;
  const HapticDevice device(p, 1e-3);
  HapticDeviceState s = device.MakeState(0.0);
  double previous = s.measured_position;
  int steps = 0;
  for (int k = 0; k < 2000; ++k) {
    device.Step(0.01, 0.0, &s);  // slow drift, terminal velocity 20 mm/s → ≲ 0.4 count per tick
    const double counts = s.measured_position / 55e-6;
    EXPECT_NEAR(counts, std::round(counts), 1e-9);                        // a whole number of counts
    EXPECT_LE(std::abs(s.measured_position - s.position), 27.5e-6 + 1e-18);  // |error| ≤ Δ/2
    const double jump = s.measured_position - previous;
    if (jump != 0.0) {
      EXPECT_NEAR(jump, 55e-6, 1e-15);  // one count at a time at this speed
      ++steps;
    }
    previous = s.measured_position;
  }
  EXPECT_NEAR(steps, std::round(s.position / 55e-6), 1.0);
  // The filtered backward difference follows the true terminal velocity 0.01/0.5 = 20 mm/s (quantisation ripple:
  // one count per tick through a 50 Hz filter, a = 0.27 → ≤ 0.27·55 mm/s; measured mean is far closer).
  EXPECT_NEAR(s.velocity_estimate, s.velocity, 0.27 * 0.055);
}

TEST(HapticDeviceTest, VelocityEstimateLagsLikeAFirstOrderFilter) {
  const HapticDevice device(Ideal(), 1e-3);
  HapticDeviceState s = device.MakeState(0.0);
  for (int k = 0; k < 3000; ++k) device.Step(1.0, 0.0, &s);
  // After 3 s = 15τ the true velocity is 2·(1 − e^(−15)); the ideal-encoder backward difference is the mean
  // velocity of each tick, and the filter adds a lag of 1/(2π·50 Hz) = 3.2 ms on a ramp of 2·e^(−15)/τ m/s².
  const double remaining = 2.0 * std::exp(-15.0);
  EXPECT_NEAR(s.velocity, 2.0, remaining + 1e-12);
  EXPECT_NEAR(s.velocity_estimate, s.velocity, remaining * (1e-3 + 3.2e-3) / 0.2 * 1.5);
}

TEST(HapticDeviceTest, CoulombFrictionSticksAndStopsExactly) {
  HapticDeviceParams p = Ideal();
  p.coulomb_friction = 0.05;
  const HapticDevice device(p, 1e-3);
  HapticDeviceState s = device.MakeState(0.0);
  for (int k = 0; k < 100; ++k) device.Step(0.03, 0.019, &s);  // |F| = 0.049 N ≤ F_c: stiction holds
  EXPECT_EQ(s.position, 0.0);
  EXPECT_EQ(s.velocity, 0.0);
  // Coasting from v0 = 0.1 m/s with no force: m·v̇ = −b·v − F_c stops at t* = τ·ln(1 + b·v0/F_c) after
  // x* = τ·(v0 − (F_c/b)·ln(1 + b·v0/F_c)); the step hits t* in closed form, so only rounding remains.
  s = device.MakeState(0.0);
  s.velocity = 0.1;
  const double tau = 0.2;
  const double x_star = tau * (0.1 - 0.1 * std::log(1.0 + 0.5 * 0.1 / 0.05));
  for (int k = 0; k < 1000; ++k) device.Step(0.0, 0.0, &s);
  EXPECT_EQ(s.velocity, 0.0);  // stopped, no chattering or reversal
  EXPECT_NEAR(s.position, x_star, 1e-15);
  // Above the breakaway force: terminal velocity (F − F_c)/b.
  s = device.MakeState(0.0);
  for (int k = 0; k < 3000; ++k) device.Step(0.15, 0.0, &s);
  EXPECT_NEAR(s.velocity, 0.2, 0.2 * std::exp(-15.0) + 1e-12);  // 3 s = 15τ
}

TEST(HapticDeviceTest, EndStopAndNonFiniteInput) {
  HapticDeviceParams p = Ideal();
  p.travel_upper = 0.01;
  const HapticDevice device(p, 1e-3);
  HapticDeviceState s = device.MakeState(0.0);
  DeviceStatus status = DeviceStatus::kOk;
  for (int k = 0; k < 200 && status != DeviceStatus::kAtEndStop; ++k) status = device.Step(2.0, 0.0, &s);
  EXPECT_EQ(status, DeviceStatus::kAtEndStop);
  EXPECT_EQ(s.position, 0.01);
  EXPECT_EQ(s.velocity, 0.0);
  const HapticDeviceState before = s;
  EXPECT_EQ(device.Step(std::numeric_limits<double>::quiet_NaN(), 0.0, &s), DeviceStatus::kNonFiniteInput);
  EXPECT_EQ(s.position, before.position);
  EXPECT_EQ(s.velocity_estimate, before.velocity_estimate);
}

TEST(HapticDeviceTest, ThreeAxisDeviceMatchesTheOneAxisModelAndSaturatesByNorm) {
  HapticDevice3Params p3;
  p3.encoder_resolution = 0.0;
  p3.workspace = scaling::WorkspaceBox::Centered(Eigen::Vector3d::Constant(10.0));
  const HapticDevice3 device3(p3, 1e-3);
  const HapticDevice device1(Ideal(), 1e-3);
  HapticDevice3State s3 = device3.MakeState(Eigen::Vector3d::Zero());
  HapticDeviceState sx = device1.MakeState(0.0), sz = device1.MakeState(0.0);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(device3.Step(Eigen::Vector3d(0.3, 0.0, -0.2), Eigen::Vector3d::Zero(), &s3), DeviceStatus::kOk);
    device1.Step(0.3, 0.0, &sx);
    device1.Step(-0.2, 0.0, &sz);
  }
  EXPECT_EQ(s3.p_MH.x(), sx.position);
  EXPECT_EQ(s3.p_MH.z(), sz.position);
  EXPECT_EQ(s3.p_MH.y(), 0.0);
  // Norm saturation: (3, 0, −4) N → 3 N along the same direction.
  EXPECT_EQ(device3.Step(Eigen::Vector3d::Zero(), Eigen::Vector3d(3.0, 0.0, -4.0), &s3),
            DeviceStatus::kForceSaturated);
  EXPECT_NEAR(s3.f_a_M.norm(), 3.0, 1e-15);
  EXPECT_NEAR(s3.f_a_M.x() / s3.f_a_M.z(), -0.75, 1e-15);
  // Limits → params.
  const HapticDevice3Params from = HapticDevice3Params::FromLimits(HapticDeviceLimits{});
  EXPECT_EQ(from.max_force, 3.0);
  EXPECT_EQ(from.encoder_resolution, 55e-6);
}

TEST(HapticDeviceTest, StepDoesNotAllocate) {
  const HapticDevice device(HapticDeviceParams{}, 1e-3);
  const HapticDevice3 device3(HapticDevice3Params{}, 1e-3);
  HapticDeviceState s = device.MakeState(0.0);
  HapticDevice3State s3 = device3.MakeState(Eigen::Vector3d::Zero());
  const long before = testing::g_allocation_count.load();
  for (int k = 0; k < 1000; ++k) {
    device.Step(std::sin(0.01 * k), 0.5, &s);
    device3.Step(Eigen::Vector3d(0.1, std::cos(0.01 * k), 0.0), Eigen::Vector3d::Constant(5.0), &s3);
  }
  EXPECT_EQ(testing::g_allocation_count.load(), before);
}

TEST(HapticDeviceTest, Validation) {
  HapticDeviceParams p;
  p.mass = 0.0;
  try {
    HapticDevice device(p, 1e-3);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "haptic_device.mass (0 kg) must be > 0");
  }
  EXPECT_THROW(HapticDevice(HapticDeviceParams{}, 0.0), common::ValidationError);
  HapticDevice3Params p3;
  p3.max_force = -1.0;
  EXPECT_THROW(HapticDevice3(p3, 1e-3), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
