#include "apps/session_devices.h"

#include <array>
#include <string_view>

#include "assembly/device_setup.h"
#include "assembly/distributed_setup.h"
#include "assembly/ros2_setup.h"
#include "common/enum_names.h"
#include "devices/evdev_driver.h"
#include "liveview/browser_driver.h"
#include "teleop_dds/ros2_device.h"

namespace nanoteleop::apps {

namespace {

enum class SessionDevice { kSim, kEvdev, kRos2, kBrowser };

constexpr common::NameTable<SessionDevice, 4> kSessionDeviceNames = {{
    {SessionDevice::kSim, "sim"},
    {SessionDevice::kEvdev, "evdev"},
    {SessionDevice::kRos2, "ros2"},
    {SessionDevice::kBrowser, "browser"},
}};

}  // namespace

std::vector<std::string> SessionDeviceNames() {
  std::vector<std::string> names;
  for (const auto& [device, name] : kSessionDeviceNames) names.emplace_back(name);
  return names;
}

std::unique_ptr<teleop::HapticDriver> MakeHapticDriver(const std::string& name, const SessionDeviceOptions& options) {
  switch (common::ParseName(kSessionDeviceNames, "--device", name)) {
    case SessionDevice::kSim:
      return nullptr;
    case SessionDevice::kEvdev:  // device.evdev.*
      return std::make_unique<devices::EvdevDriver>(assembly::BuildEvdevParams(*options.scenario));
    case SessionDevice::kRos2: {  // device.ros2.*, the ros2.*_topic names, on dds.domain_id
      teleop_dds::Ros2TopicParams topics;
      topics.domain_id = assembly::BuildDistributedSetup(*options.scenario).domain_id;
      topics.topics = assembly::BuildRos2TopicNames(*options.scenario);
      return std::make_unique<teleop_dds::Ros2Device>(topics, assembly::BuildRos2DeviceParams(*options.scenario));
    }
    case SessionDevice::kBrowser: {
      // The page's mouse as the hand (liveview/browser_driver.h), with the master's limits.
      liveview::BrowserDriverProfile profile;
      profile.limits = assembly::BuildHapticDeviceLimits(*options.scenario);
      return std::make_unique<liveview::BrowserDriver>(profile);
    }
  }
  return nullptr;
}

}  // namespace nanoteleop::apps
