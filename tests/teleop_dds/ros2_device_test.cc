// The ros2 device (teleop_dds/ros2_device.h) against a fake ROS 2 haptic-device driver in another process
// (tests/teleop_dds/ros2_fake_driver.cc: plain Cyclone, its own copy of the ROS 2 types) over loopback DDS: the poses
// it publishes arrive as readings (velocity from the stamps, stale, disconnected after the timeout), and the wrenches
// it gets back for a virtual spring carry the sign, the magnitude and the peak-force clamp, in the device's frame.
//
// Domain from the test's name (tests/teleop_dds/dds_test_support.h); topics carry the process id, since ROS 2 topics
// have no partition, so two runs at once (two worktrees) exchange nothing.

#include "teleop_dds/ros2_device.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "common/error.h"
#include "tests/teleop_dds/dds_test_support.h"
#include "tests/teleop_dds/ros2_peer_support.h"

namespace nanoteleop::teleop_dds {
namespace {

using teleop::HapticDriverReading;
using teleop::HapticDriverStatus;

std::string FakeDriver(const std::string& arguments) {
  return testing::PeerCommand(NANOTELEOP_ROS2_FAKE_DRIVER, arguments);
}

Ros2TopicParams TestTopics() {
  Ros2TopicParams params;
  params.domain_id = testing::TestParams().domain_id;
  const std::string prefix = "/nanoteleop_test_" + std::to_string(getpid());
  params.topics.tip_wrench = prefix + "/tip_wrench";
  params.topics.handle_wrench = prefix + "/force_command";
  params.topics.tip_position = prefix + "/tip_position";
  params.topics.tip_gap = prefix + "/tip_gap";
  params.topics.device_pose = prefix + "/pose";
  return params;
}

std::string DdsTopic(const std::string& ros_name) { return "rt" + ros_name; }

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The rules of the params are tests/teleop/ros2_device_params_test.cc's; the device applies them at construction.
TEST(Ros2DeviceTest, ParamsAreValidatedAtConstruction) {
  teleop::Ros2DeviceParams device;
  device.force_sign = 2.0;
  EXPECT_THROW(Ros2Device(TestTopics(), device), common::ValidationError);
  Ros2TopicParams topics = TestTopics();
  topics.domain_id = 233;
  EXPECT_THROW(Ros2Device(topics, teleop::Ros2DeviceParams{}), common::ValidationError);
}

// No driver: disconnected, and WriteForce publishes nothing (there is no pose to answer).
TEST(Ros2DeviceTest, WithoutADriverItIsDisconnected) {
  Ros2Device device(TestTopics(), teleop::Ros2DeviceParams{});
  EXPECT_TRUE(device.renders_force());
  EXPECT_EQ(device.name(), "ros2");
  HapticDriverReading reading;
  EXPECT_EQ(device.Read(reading), HapticDriverStatus::kDisconnected);
  device.WriteForce(Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_EQ(device.topics().counters().published, 0u);
}

// The fake driver moves its handle at a constant velocity with stamps 2 ms apart: the readings follow it, the
// velocity estimate converges to it (50 Hz low-pass: after 50 poses the error is below 1e-6 of it; poses taken
// together skip stamps but every backward difference is still the velocity), and once the driver stops the device
// is stale, then disconnected after the timeout.
TEST(Ros2DeviceTest, PosesGiveReadingsTheVelocityFromTheStampsAndSilenceDisconnects) {
  const Ros2TopicParams topics = TestTopics();
  teleop::Ros2DeviceParams params;
  params.timeout_s = 0.3;
  Ros2Device device(topics, params);
  const Eigen::Vector3d v(0.01, -0.02, 0.005);
  FILE* driver = popen(FakeDriver("ramp " + std::to_string(topics.domain_id) + " " +
                                  DdsTopic(topics.topics.device_pose) + " 0.01 -0.02 0.005")
                           .c_str(),
                       "w");
  ASSERT_NE(driver, nullptr);
  HapticDriverReading reading;
  int fresh = 0;
  const double start = Now();
  while (fresh < 200 && Now() - start < 10.0) {
    if (device.Read(reading) == HapticDriverStatus::kOk) ++fresh;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(fresh, 200) << "the driver's poses did not arrive";
  EXPECT_TRUE(reading.v_MH.isApprox(v, 1e-6)) << reading.v_MH.transpose();
  EXPECT_GT(reading.p_MH.x(), 0.0);
  EXPECT_NEAR(reading.p_MH.y(), -2.0 * reading.p_MH.x(), 1e-15);  // the position is the driver's, bit for bit
  EXPECT_EQ(reading.buttons, teleop::kButtonPrimary);  // the dead-man held while the driver publishes
  pclose(driver);  // closes its standard input: it stops publishing and exits
  HapticDriverStatus status = HapticDriverStatus::kOk;
  while (status == HapticDriverStatus::kOk) status = device.Read(reading);  // what was still in flight
  EXPECT_EQ(status, HapticDriverStatus::kStale);
  const double last = reading.time_s;
  while (status == HapticDriverStatus::kStale && Now() - last < 5.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    status = device.Read(reading);
  }
  EXPECT_EQ(status, HapticDriverStatus::kDisconnected);
  EXPECT_GE(Now() - last, params.timeout_s);
  EXPECT_EQ(reading.v_MH, Eigen::Vector3d::Zero());
  EXPECT_EQ(reading.buttons, 0u);  // released with the stream
  EXPECT_EQ(reading.time_s, last);  // the last reading's time and position are kept
}

// The loop of a session in miniature: read the pose, render a virtual spring f_M = −K·p_MH, write it. The fake driver
// checks each wrench it gets back against its own pose: force_sign, the spring's magnitude, the clamp at the
// device's peak force (the last pose), the frame id.
void RunSpring(double force_sign) {
  const Ros2TopicParams topics = TestTopics();
  teleop::Ros2DeviceParams params;
  params.frame_id = "omni_base";
  params.force_sign = force_sign;
  params.limits.peak_force = 2.5;
  params.limits.continuous_force = 0.9;
  constexpr double kStiffness = 400.0;  // N/m: 0.4 N at 1 mm; 23 N at the last pose, clamped to 2.5 N
  Ros2Device device(topics, params);
  const std::string command = FakeDriver("render " + std::to_string(topics.domain_id) + " " +
                                         DdsTopic(topics.topics.device_pose) + " " +
                                         DdsTopic(topics.topics.handle_wrench) + " omni_base " +
                                         std::to_string(force_sign) + " 400 2.5");
  FILE* driver = popen(command.c_str(), "r");
  ASSERT_NE(driver, nullptr);
  std::atomic<bool> done{false};
  std::thread loop([&] {
    HapticDriverReading reading;
    while (!done.load()) {
      const HapticDriverStatus status = device.Read(reading);
      if (status != HapticDriverStatus::kDisconnected) device.WriteForce(-kStiffness * reading.p_MH);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, driver) != nullptr) output += buffer;
  const int status = pclose(driver);
  done = true;
  loop.join();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  EXPECT_NE(output.find("pose 3 force"), std::string::npos) << output;
  EXPECT_EQ(output.find("wrong"), std::string::npos) << output;
}

TEST(Ros2DeviceTest, WrenchesCarryTheSignTheSpringAndTheClamp) { RunSpring(1.0); }

TEST(Ros2DeviceTest, ANegativeSignFlipsTheWrench) { RunSpring(-1.0); }

}  // namespace
}  // namespace nanoteleop::teleop_dds
