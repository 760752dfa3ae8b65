#include "assembly/device_setup.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "assembly/ros2_setup.h"
#include "config/scenario.h"
#include "config/scenario_schema.h"

namespace nanoteleop::assembly {
namespace {

config::Scenario Load(const std::string& yaml) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlText(yaml, "device.yaml");
  return scenario;
}

// The schema's defaults are the structs' own, so a scenario without device keys opens the struct's device.
TEST(DeviceSetupTest, DefaultsMatchTheStructs) {
  config::Scenario scenario = Load("run:\n  seed: 1\n");
  const devices::EvdevParams params = BuildEvdevParams(scenario);
  const devices::EvdevParams defaults;
  EXPECT_EQ(params.path, defaults.path);
  EXPECT_EQ(params.path_key, "device.evdev.path");
  EXPECT_EQ(params.mode, defaults.mode);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(params.axes[i].code, defaults.axes[i].code);
    EXPECT_EQ(params.axes[i].inverted, defaults.axes[i].inverted);
  }
  EXPECT_EQ(params.buttons, defaults.buttons);
  EXPECT_EQ(params.dead_band, defaults.dead_band);
  EXPECT_EQ(params.speed, defaults.speed);
  EXPECT_EQ(params.velocity_cutoff_hz, defaults.velocity_cutoff_hz);
  const teleop::HapticDeviceLimits limits;
  EXPECT_EQ(params.limits.peak_force, limits.peak_force);
  EXPECT_EQ(params.limits.continuous_force, limits.continuous_force);
  EXPECT_EQ(params.limits.max_damping, limits.max_damping);
  EXPECT_EQ(params.limits.encoder_resolution, limits.encoder_resolution);
  EXPECT_EQ(params.limits.loop_rate, limits.loop_rate);
}

TEST(DeviceSetupTest, GivenKeysAreUsed) {
  config::Scenario scenario =
      Load("device:\n  evdev:\n    path: /dev/input/by-id/usb-3Dconnexion-event-joystick\n    mode: rate\n"
           "    axes: -ABS_Y ABS_X none\n    buttons: BTN_TRIGGER none\n    dead_band: 0.1\n    speed: 20 mm/s\n"
           "  velocity_cutoff: 30 Hz\nmaster:\n  max_force: 8 N\n  continuous_force: 2 N\nloop:\n  rate: 2 kHz\n");
  const devices::EvdevParams params = BuildEvdevParams(scenario);
  EXPECT_EQ(params.path, "/dev/input/by-id/usb-3Dconnexion-event-joystick");
  EXPECT_EQ(params.mode, devices::EvdevMode::kRate);
  EXPECT_EQ(params.axes[0].code, 1);
  EXPECT_TRUE(params.axes[0].inverted);
  EXPECT_EQ(params.axes[2].code, devices::kEvdevNone);
  EXPECT_EQ(params.buttons[0], 0x120);
  EXPECT_EQ(params.buttons[1], devices::kEvdevNone);
  EXPECT_DOUBLE_EQ(params.dead_band, 0.1);
  EXPECT_DOUBLE_EQ(params.speed, 0.02);
  EXPECT_DOUBLE_EQ(params.velocity_cutoff_hz, 30.0);
  EXPECT_DOUBLE_EQ(params.limits.peak_force, 8.0);
  EXPECT_DOUBLE_EQ(params.limits.continuous_force, 2.0);
  EXPECT_DOUBLE_EQ(params.limits.loop_rate, 2000.0);
  EXPECT_TRUE(scenario.GivenKeysNotRead().empty());
}

TEST(DeviceSetupTest, ABadValueIsRefusedOnItsKey) {
  auto message = [](const std::string& yaml) {
    try {
      BuildEvdevParams(Load(yaml));
    } catch (const config::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("device:\n  evdev:\n    axes: ABS_X ABS_Q ABS_Z\n"),
            "device.yaml:3: device.evdev.axes: ABS_X ABS_Q ABS_Z: EvdevParams.axes (\"ABS_X ABS_Q ABS_Z\") must name "
            "EV_ABS axes (ABS_X … ABS_RZ, ABS_HAT0X …, a code 0 … 63 or none)");
  EXPECT_EQ(message("device:\n  evdev:\n    buttons: BTN_0\n"),
            "device.yaml:3: device.evdev.buttons: BTN_0: EvdevParams.buttons (\"BTN_0\") must be two buttons (primary "
            "secondary), e.g. \"BTN_0 BTN_1\"");
  EXPECT_EQ(message("device:\n  evdev:\n    dead_band: 1\n").substr(0, 47),
            "device.yaml:3: device.evdev.dead_band: 1: Evdev");
  EXPECT_EQ(message("master:\n  continuous_force: 5 N\n").substr(0, 45),
            "device.yaml:2: master.continuous_force: 5 N: ");
}

TEST(DeviceSetupTest, Ros2DeviceDefaultsAndGivenKeys) {
  config::Scenario defaults = Load("run:\n  seed: 1\n");
  const teleop::Ros2DeviceParams built = BuildRos2DeviceParams(defaults);
  const teleop::Ros2DeviceParams plain;
  EXPECT_EQ(built.frame_id, plain.frame_id);
  EXPECT_EQ(built.force_sign, plain.force_sign);
  EXPECT_EQ(built.timeout_s, plain.timeout_s);
  EXPECT_EQ(built.velocity_cutoff_hz, plain.velocity_cutoff_hz);
  EXPECT_EQ(built.limits.peak_force, plain.limits.peak_force);

  config::Scenario scenario = Load(
      "device:\n  ros2:\n    frame_id: omni_base\n    force_sign: -1\n    timeout: 50 ms\n"
      "master:\n  max_force: 3.3 N\nros2:\n  device_pose_topic: /omni/pose\n");
  const teleop::Ros2DeviceParams params = BuildRos2DeviceParams(scenario);
  EXPECT_EQ(params.frame_id, "omni_base");
  EXPECT_EQ(params.force_sign, -1.0);
  EXPECT_DOUBLE_EQ(params.timeout_s, 0.05);
  EXPECT_DOUBLE_EQ(params.limits.peak_force, 3.3);
  EXPECT_EQ(BuildRos2TopicNames(scenario).device_pose, "/omni/pose");  // whatever ros2.enabled says
  EXPECT_TRUE(scenario.GivenKeysNotRead().empty());
  try {
    BuildRos2DeviceParams(Load("device:\n  ros2:\n    frame_id: base link\n"));
    ADD_FAILURE() << "accepted";
  } catch (const config::ScenarioError& e) {
    EXPECT_STREQ(e.what(), "device.yaml:3: device.ros2.frame_id: base link: Ros2DeviceParams.frame_id (\"base link\") "
                           "must be 1 to 255 printable ASCII characters without spaces");
  }
}

}  // namespace
}  // namespace nanoteleop::assembly
