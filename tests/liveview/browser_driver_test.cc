#include "liveview/browser_driver.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include <gtest/gtest.h>

#include "common/error.h"
#include "liveview/view_server.h"
#include "tests/liveview/loopback_client.h"

namespace nanoteleop::liveview {
namespace {

using std::chrono::milliseconds;

TEST(BrowserDriverTest, IsAnInputOnlyDeviceNamedBrowserWithItsProfilesLimits) {
  BrowserDriverProfile profile;
  profile.limits.peak_force = 2.0;
  profile.limits.workspace = scaling::WorkspaceBox::Centered({0.1, 0.05, 0.02});
  const BrowserDriver driver(profile);
  EXPECT_EQ(driver.name(), "browser");
  EXPECT_FALSE(driver.renders_force());
  EXPECT_EQ(driver.limits().peak_force, 2.0);
  EXPECT_EQ(driver.limits().workspace.upper.y(), 0.05);
  BrowserDriverProfile bad;
  bad.limits.continuous_force = 5.0;  // above the peak force
  EXPECT_THROW(BrowserDriver{bad}, common::ValidationError);
  BrowserDriverProfile no_cutoff;
  no_cutoff.velocity_cutoff_Hz = 0.0;
  try {
    BrowserDriver driver(no_cutoff);
    FAIL() << "expected a refusal";
  } catch (const common::ValidationError& error) {
    EXPECT_NE(std::string(error.what()).find("BrowserDriverProfile.velocity_cutoff_Hz"), std::string::npos)
        << error.what();
  }
}

TEST(BrowserDriverTest, ReadReturnsTheNewestHandOnceThenStale) {
  BrowserDriver driver;
  teleop::HapticDriverReading reading;
  EXPECT_EQ(driver.Read(reading), teleop::HapticDriverStatus::kStale);  // nothing from the page yet
  EXPECT_EQ(reading.p_MH, Eigen::Vector3d::Zero());                     // the default workspace's centre
  driver.Submit({0.01, 0.02, 0.005}, teleop::kButtonPrimary);
  driver.Submit({0.02, 0.02, 0.005}, teleop::kButtonPrimary);
  ASSERT_EQ(driver.Read(reading), teleop::HapticDriverStatus::kOk);
  EXPECT_EQ(reading.p_MH, Eigen::Vector3d(0.02, 0.02, 0.005));  // the newest of the two
  EXPECT_EQ(reading.buttons, teleop::kButtonPrimary);
  EXPECT_GT(reading.v_MH.x(), 0.0);  // moved +x since the previous position
  EXPECT_EQ(reading.v_MH.y(), 0.0);
  teleop::HapticDriverReading again;
  EXPECT_EQ(driver.Read(again), teleop::HapticDriverStatus::kStale);
  EXPECT_EQ(again.p_MH, reading.p_MH);
  EXPECT_EQ(again.time_s, reading.time_s);
}

TEST(BrowserDriverTest, SubmitClampsTheHandOntoTheWorkspace) {
  BrowserDriverProfile profile;
  profile.limits.workspace = scaling::WorkspaceBox::Centered({0.1, 0.05, 0.02});
  BrowserDriver driver(profile);
  driver.Submit({1.0, -1.0, 0.01}, 0);
  teleop::HapticDriverReading reading;
  ASSERT_EQ(driver.Read(reading), teleop::HapticDriverStatus::kOk);
  EXPECT_EQ(reading.p_MH, Eigen::Vector3d(0.1, -0.05, 0.01));
}

// The page's "hand" message reaches the driver through the server, and the hello tells the page the workspace.
TEST(BrowserDriverTest, ThePagesHandMessagesReachTheDriverThroughTheServer) {
  live::LatestValue<live::LiveFrame> frames;
  BrowserDriver driver;
  ViewServerOptions options;
  options.port = 0;
  ViewServer server(options, frames, SceneDescription{}, &driver);
  testing::WebSocketClient page(server.port(), "/ws");
  ASSERT_TRUE(page.connected());
  ASSERT_GE(page.WaitFor(1, milliseconds(2000)), 1u);
  const nlohmann::json hello = nlohmann::json::parse(page.messages()[0]);
  EXPECT_EQ(hello["hand"]["device"], "browser");
  EXPECT_EQ(hello["hand"]["workspace_upper_m"][0], driver.limits().workspace.upper.x());

  page.Send(R"({"type":"hand","p_m":[0.03,-0.01,0.002],"buttons":1})");
  teleop::HapticDriverReading reading;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(2000);
  while (driver.Read(reading) != teleop::HapticDriverStatus::kOk && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(1));
  }
  EXPECT_EQ(reading.p_MH, Eigen::Vector3d(0.03, -0.01, 0.002));
  EXPECT_EQ(reading.buttons, 1u);
  page.Send(R"({"type":"hand","p_m":[0.03,null,0.002]})");  // not a position: ignored
  std::this_thread::sleep_for(milliseconds(100));
  EXPECT_EQ(driver.Read(reading), teleop::HapticDriverStatus::kStale);
}

}  // namespace
}  // namespace nanoteleop::liveview
