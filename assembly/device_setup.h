#pragma once
/// Scenario → the live devices of `nanoteleop session --device` (docs/live.md "Devices"; keys `device.*`,
/// docs/scenario.md). Device configuration, not a model parameter: no run reads it, and a session reads only the
/// keys of the device it opens (so another device's keys given in the scenario are listed as not used).
///
/// Both devices built here report the master's limits (teleop::HapticDeviceLimits): peak and continuous force from
/// `master.max_force` and `master.continuous_force`, the largest renderable damping from `master.damping` (the
/// physical damping b_m, the bound of teleop/device_limits.h), the encoder resolution from
/// `master.encoder_resolution`, the servo rate from `loop.rate`; stiffness and workspace keep the struct's defaults.

#include "config/scenario.h"
#include "devices/evdev_driver.h"
#include "teleop/device_limits.h"
#include "teleop/ros2_device_params.h"

namespace nanoteleop::assembly {

/// The limits above. Throws config::ScenarioError naming the key (`master.continuous_force (5 N) must be <=
/// master.max_force (3 N)`).
teleop::HapticDeviceLimits BuildHapticDeviceLimits(const config::Scenario& scenario);

/// `device.evdev.*` and `device.velocity_cutoff` as the params of devices::EvdevDriver (path_key names the key, so
/// an error at open reads `device.evdev.path (/dev/input/event9): no such device`), with the limits above. Throws
/// config::ScenarioError on the key of a value that breaks a rule, e.g. `touch.yaml:4: device.evdev.axes: ABS_X
/// ABS_Q ABS_Z: EvdevParams.axes ("ABS_X ABS_Q ABS_Z") must name EV_ABS axes (…)`.
devices::EvdevParams BuildEvdevParams(const config::Scenario& scenario);

/// `device.ros2.*` and `device.velocity_cutoff` as the params of the `ros2` device (teleop_dds/ros2_device.h), with
/// the limits above; its topics are the `ros2.*_topic` names (assembly/ros2_setup.h, BuildRos2TopicNames) on the
/// session's DDS domain. Throws config::ScenarioError on the key of a value that breaks a rule.
teleop::Ros2DeviceParams BuildRos2DeviceParams(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
