#include "teleop/device_limits.h"

#include <gtest/gtest.h>

#include "common/validation.h"

namespace nanoteleop::teleop {
namespace {

TEST(DeviceLimitsTest, PassivityBoundsMatchV17AndSection94) {
  // docs/models.md V17: b = 2 N·s/m at T = 1 ms → 4000 N/m; §9.4: b = 0.01 → 20 N/m; b = 2 at 0.1 ms → 40 kN/m.
  // Few ulps.
  EXPECT_NEAR(CalcPassiveStiffnessBound(2.0, 1e-3, 0.0), 4000.0, 1e-9);
  EXPECT_NEAR(CalcPassiveStiffnessBound(0.01, 1e-3, 0.0), 20.0, 1e-12);
  EXPECT_NEAR(CalcPassiveStiffnessBound(2.0, 1e-4, 0.0), 40000.0, 1e-8);
  // Rendered damping eats into the budget: 2·(0.5 − 0.2)/1 ms = 600 N/m.
  EXPECT_NEAR(CalcPassiveStiffnessBound(0.5, 1e-3, -0.2), 600.0, 1e-10);
  // Abbott–Okamura: 2·f_c/Δ = 2·0.02/55 µm = 727 N/m < 2b/T = 1000 N/m.
  EXPECT_NEAR(CalcQuantizedPassiveStiffnessBound(0.5, 1e-3, 0.02, 55e-6), 0.04 / 55e-6, 1e-9);
  EXPECT_NEAR(CalcQuantizedPassiveStiffnessBound(0.5, 1e-3, 0.0, 55e-6), 1000.0, 1e-10);
}

TEST(DeviceLimitsTest, DefaultsAreSection12AndValid) {
  const HapticDeviceLimits limits;
  EXPECT_NO_THROW(limits.ValidateOrThrow());
  EXPECT_EQ(limits.peak_force, 3.0);
  EXPECT_EQ(limits.continuous_force, 0.9);
  EXPECT_DOUBLE_EQ(limits.time_step(), 1e-3);
}

TEST(DeviceLimitsTest, ValidationMessages) {
  HapticDeviceLimits limits;
  limits.continuous_force = 5.0;
  try {
    limits.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "haptic_device_limits.continuous_force (5 N) must be <= peak_force (3 N)");
  }
  limits = {};
  limits.loop_rate = 0.0;
  EXPECT_THROW(limits.ValidateOrThrow(), common::ValidationError);
  limits = {};
  limits.workspace.lower.x() = 1.0;
  EXPECT_THROW(limits.ValidateOrThrow(), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
