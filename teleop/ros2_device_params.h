#pragma once
/// The `ros2` device of a live session (teleop_dds/ros2_device.h, docs/live.md "Devices"): how the pose of a ROS 2
/// haptic-device driver is read and how the force it renders is written, as plain values, so both the scenario
/// builder (assembly/device_setup.h, keys `device.*`) and the DDS module use the one definition (as
/// teleop/ros2_names.h does for the topic names).
///
/// Sign convention: the wrench published is f_W = force_sign·f_M, f_M the force on the hand in the device base frame
/// M (teleop/haptic_driver.h). +1 for a driver that renders the wrench it receives as the force on the user's hand
/// (the convention of the ROS 2 drivers of impedance devices); −1 for one that expects the reaction on the device.
/// The magnitude is clamped to limits.peak_force before the sign is applied (the direction is kept).

#include <string>

#include "teleop/device_limits.h"

namespace nanoteleop::teleop {

struct Ros2DeviceParams {
  std::string frame_id = "master_base";  ///< header.frame_id of the wrench: the driver's base frame (M)
  double force_sign = 1.0;               ///< +1 or −1 (above)
  double timeout_s = 0.1;                ///< s, silence of the pose stream after which Read says kDisconnected, > 0
  double velocity_cutoff_hz = 50.0;      ///< Hz, low-pass of the velocity estimated from the pose stamps, > 0
  HapticDeviceLimits limits;             ///< reported by limits(); peak_force clamps the wrench

  /// Throws common::ValidationError naming the field (`Ros2DeviceParams.force_sign (2) must be +1 or -1`, or
  /// `Ros2DeviceParams.frame_id ("a b") must be 1 to 255 printable ASCII characters without spaces`).
  void ValidateOrThrow() const;
};

}  // namespace nanoteleop::teleop
