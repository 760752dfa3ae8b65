#pragma once
// The devices of `nanoteleop session --device NAME` (docs/live.md "Devices"): one place that turns a name into a
// teleop::HapticDriver, so each device path (ros2, evdev, browser, a vendor SDK) is one branch here and one file
// behind teleop/haptic_driver.h.

#include <memory>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "teleop/haptic_driver.h"

namespace nanoteleop::apps {

/// What a device may need besides its name.
struct SessionDeviceOptions {
  const config::Scenario* scenario = nullptr;  ///< the session's scenario (never null when called by the command)
};

/// The names --device accepts, in the order --help lists them.
std::vector<std::string> SessionDeviceNames();

/// The driver of device `name`; nullptr for `sim` (the simulated device and operator model, steered by the keys).
/// Throws common::ValidationError for a name it does not know, listing the known ones.
std::unique_ptr<teleop::HapticDriver> MakeHapticDriver(const std::string& name, const SessionDeviceOptions& options);

}  // namespace nanoteleop::apps
