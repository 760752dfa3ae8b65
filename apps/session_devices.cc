#include "apps/session_devices.h"

#include <array>
#include <string_view>

#include "common/enum_names.h"

namespace nanoteleop::apps {

namespace {

enum class SessionDevice { kSim };

constexpr common::NameTable<SessionDevice, 1> kSessionDeviceNames = {{
    {SessionDevice::kSim, "sim"},
}};

}  // namespace

std::vector<std::string> SessionDeviceNames() {
  std::vector<std::string> names;
  for (const auto& [device, name] : kSessionDeviceNames) names.emplace_back(name);
  return names;
}

std::unique_ptr<teleop::HapticDriver> MakeHapticDriver(const std::string& name, const SessionDeviceOptions&) {
  switch (common::ParseName(kSessionDeviceNames, "--device", name)) {
    case SessionDevice::kSim:
      return nullptr;
  }
  return nullptr;
}

}  // namespace nanoteleop::apps
