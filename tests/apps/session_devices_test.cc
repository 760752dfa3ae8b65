#include "apps/session_devices.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "config/scenario.h"
#include "config/scenario_schema.h"

namespace nanoteleop::apps {
namespace {

config::Scenario Scenario(const std::vector<std::string>& sets) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=teleoperation");
  for (const std::string& set : sets) scenario.ApplySet(set);
  return scenario;
}

TEST(SessionDevicesTest, NamesAndRefusal) {
  EXPECT_EQ(SessionDeviceNames(), (std::vector<std::string>{"sim", "evdev", "ros2", "browser"}));
  const config::Scenario scenario = Scenario({});
  EXPECT_EQ(MakeHapticDriver("sim", {&scenario}), nullptr);
  try {
    MakeHapticDriver("phantom", {&scenario});
    ADD_FAILURE() << "accepted";
  } catch (const common::ValidationError& e) {
    EXPECT_STREQ(e.what(), "--device (\"phantom\") must be one of sim, evdev, ros2, browser");
  }
}

// The evdev branch opens the device of device.evdev.path; an error names the key and the path.
TEST(SessionDevicesTest, EvdevOpensTheScenariosPath) {
  const config::Scenario scenario = Scenario({"device.evdev.path=/dev/input/event-nanoteleop-absent"});
  try {
    MakeHapticDriver("evdev", {&scenario});
    ADD_FAILURE() << "opened";
  } catch (const common::IoError& e) {
    EXPECT_STREQ(e.what(), "device.evdev.path (/dev/input/event-nanoteleop-absent): no such device");
  }
}

// The ros2 branch runs the device on dds.domain_id with the scenario's topics: it renders force and, with no driver
// publishing, reads disconnected.
TEST(SessionDevicesTest, Ros2RunsOnTheScenariosDomainAndTopics) {
  const int domain = 1 + static_cast<int>(getpid() % 230);
  const config::Scenario scenario =
      Scenario({"dds.domain_id=" + std::to_string(domain),
                "ros2.device_pose_topic=/nanoteleop_test_" + std::to_string(getpid()) + "/pose",
                "device.ros2.force_sign=-1"});
  const std::unique_ptr<teleop::HapticDriver> driver = MakeHapticDriver("ros2", {&scenario});
  ASSERT_NE(driver, nullptr);
  EXPECT_EQ(driver->name(), "ros2");
  EXPECT_TRUE(driver->renders_force());
  teleop::HapticDriverReading reading;
  EXPECT_EQ(driver->Read(reading), teleop::HapticDriverStatus::kDisconnected);
}

}  // namespace
}  // namespace nanoteleop::apps
