#include "teleop/ros2_device_params.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace nanoteleop::teleop {
namespace {

std::string Refusal(const Ros2DeviceParams& params) {
  try {
    params.ValidateOrThrow();
  } catch (const common::ValidationError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Ros2DeviceParamsTest, EveryRuleNamesItsField) {
  EXPECT_EQ(Refusal(Ros2DeviceParams{}), "accepted");
  Ros2DeviceParams params;
  params.force_sign = -1.0;
  EXPECT_EQ(Refusal(params), "accepted");
  params.force_sign = 2.0;
  EXPECT_EQ(Refusal(params), "Ros2DeviceParams.force_sign (2) must be +1 or -1");
  params = {};
  params.frame_id = "base link";
  EXPECT_EQ(Refusal(params),
            "Ros2DeviceParams.frame_id (\"base link\") must be 1 to 255 printable ASCII characters without spaces");
  params.frame_id = "";
  EXPECT_EQ(Refusal(params).substr(0, 29), "Ros2DeviceParams.frame_id (\"\"");
  params.frame_id = std::string(256, 'a');
  EXPECT_NE(Refusal(params), "accepted");
  params = {};
  params.timeout_s = 0.0;
  EXPECT_EQ(Refusal(params).substr(0, 28), "Ros2DeviceParams.timeout_s (");
  params = {};
  params.velocity_cutoff_hz = -1.0;
  EXPECT_EQ(Refusal(params).substr(0, 37), "Ros2DeviceParams.velocity_cutoff_hz (");
  params = {};
  params.limits.continuous_force = 5.0;
  EXPECT_EQ(Refusal(params).substr(0, 38), "haptic_device_limits.continuous_force ");
}

}  // namespace
}  // namespace nanoteleop::teleop
