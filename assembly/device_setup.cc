#include "assembly/device_setup.h"

#include "assembly/scenario_errors.h"

namespace nanoteleop::assembly {
namespace {

constexpr FieldKey kLimitKeys[] = {
    {"haptic_device_limits.peak_force", "master.max_force"},
    {"haptic_device_limits.continuous_force", "master.continuous_force"},
    {"haptic_device_limits.max_damping", "master.damping"},
    {"haptic_device_limits.loop_rate", "loop.rate"},
    {"haptic_device_limits.encoder_resolution", "master.encoder_resolution"},
};

constexpr FieldKey kEvdevKeys[] = {
    {"EvdevParams.path", "device.evdev.path"},         {"EvdevParams.mode", "device.evdev.mode"},
    {"EvdevParams.axes", "device.evdev.axes"},         {"EvdevParams.buttons", "device.evdev.buttons"},
    {"EvdevParams.dead_band", "device.evdev.dead_band"}, {"EvdevParams.speed", "device.evdev.speed"},
    {"EvdevParams.velocity_cutoff_hz", "device.velocity_cutoff"},
};

constexpr FieldKey kRos2DeviceKeys[] = {
    {"Ros2DeviceParams.frame_id", "device.ros2.frame_id"},
    {"Ros2DeviceParams.force_sign", "device.ros2.force_sign"},
    {"Ros2DeviceParams.timeout_s", "device.ros2.timeout"},
    {"Ros2DeviceParams.velocity_cutoff_hz", "device.velocity_cutoff"},
};

teleop::HapticDeviceLimits BuildHapticDeviceLimitsOrThrow(const config::Scenario& scenario) {
  teleop::HapticDeviceLimits limits;
  limits.peak_force = scenario.GetQuantity("master.max_force");
  limits.continuous_force = scenario.GetQuantity("master.continuous_force");
  limits.max_damping = scenario.GetQuantity("master.damping");
  limits.encoder_resolution = scenario.GetQuantity("master.encoder_resolution");
  limits.loop_rate = scenario.GetQuantity("loop.rate");
  limits.ValidateOrThrow();
  return limits;
}

devices::EvdevParams BuildEvdevParamsOrThrow(const config::Scenario& scenario) {
  devices::EvdevParams params;
  params.path = scenario.GetText("device.evdev.path");
  params.path_key = "device.evdev.path";
  params.mode = devices::ParseEvdevMode(scenario.GetChoice("device.evdev.mode"));
  params.axes = devices::ParseEvdevAxes(scenario.GetText("device.evdev.axes"));
  params.buttons = devices::ParseEvdevButtons(scenario.GetText("device.evdev.buttons"));
  params.dead_band = scenario.GetQuantity("device.evdev.dead_band");
  params.speed = scenario.GetQuantity("device.evdev.speed");
  params.velocity_cutoff_hz = scenario.GetQuantity("device.velocity_cutoff");
  params.limits = BuildHapticDeviceLimits(scenario);
  params.ValidateOrThrow();
  return params;
}

teleop::Ros2DeviceParams BuildRos2DeviceParamsOrThrow(const config::Scenario& scenario) {
  teleop::Ros2DeviceParams params;
  params.frame_id = scenario.GetText("device.ros2.frame_id");
  params.force_sign = scenario.GetChoice("device.ros2.force_sign") == "-1" ? -1.0 : 1.0;
  params.timeout_s = scenario.GetQuantity("device.ros2.timeout");
  params.velocity_cutoff_hz = scenario.GetQuantity("device.velocity_cutoff");
  params.limits = BuildHapticDeviceLimits(scenario);
  params.ValidateOrThrow();
  return params;
}

}  // namespace

teleop::HapticDeviceLimits BuildHapticDeviceLimits(const config::Scenario& scenario) {
  return AsScenarioError(scenario, [&] { return BuildHapticDeviceLimitsOrThrow(scenario); }, kLimitKeys);
}

devices::EvdevParams BuildEvdevParams(const config::Scenario& scenario) {
  return AsScenarioError(scenario, [&] { return BuildEvdevParamsOrThrow(scenario); }, kEvdevKeys);
}

teleop::Ros2DeviceParams BuildRos2DeviceParams(const config::Scenario& scenario) {
  return AsScenarioError(scenario, [&] { return BuildRos2DeviceParamsOrThrow(scenario); }, kRos2DeviceKeys);
}

}  // namespace nanoteleop::assembly
