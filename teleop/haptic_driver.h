#pragma once
/// A physical haptic device (or any live input standing in for one) as a live session drives it: read the handle,
/// write a force, report the limits. One interface for every device path of `nanoteleop session --device`
/// (docs/live.md): a ROS 2 device driver (teleop_dds/), a Linux input device (devices/), the browser's mouse
/// (liveview/), and a vendor SDK (Force Dimension DHD, OpenHaptics HD, libnifalcon, CHAI3D) as one new file.
///
/// Unlike teleop::MasterDevice (teleop/master_device.h), which *simulates* the handle's dynamics under the
/// operator's force, a driver *measures* a handle that a person moves: the session's operator model is the person.
/// Per tick the loop calls `Read` once, then `WriteForce` once, at the loop rate. Both are noexcept, never allocate
/// and never block longer than the driver's documented bound (a driver that talks to another process reads the
/// newest value it already holds). Construction validates and is the only place that may allocate or throw
/// (common::ValidationError naming the device and the field).
///
/// Frames and signs: p_MH, v_MH and f_M in the device base frame M of teleop/haptic_device.h, z away from the
/// sample, so a positive f_M.z pushes the hand up. Units: SI (m, m/s, N, N/m).

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

#include "teleop/device_limits.h"

namespace nanoteleop::teleop {

/// Button bits of HapticDriverReading::buttons.
enum HapticButton : std::uint32_t {
  kButtonPrimary = 1u << 0,    ///< stylus / first button: the dead-man switch unless the profile says otherwise
  kButtonSecondary = 1u << 1,  ///< second button: clutch (indexing) while held
};

/// What one Read returned.
enum class HapticDriverStatus : std::int32_t {
  kOk = 0,
  kStale = 1,         ///< no new reading since the last Read (the previous values are repeated)
  kDisconnected = 2,  ///< the device is gone; the loop must stop rendering force
  kFault = 3,         ///< the device reported a fault (over-temperature, amplifier, …)
};

/// One reading of the handle.
struct HapticDriverReading {
  double time_s = 0.0;                             ///< s, the driver's timestamp of the reading (steady clock)
  Eigen::Vector3d p_MH = Eigen::Vector3d::Zero();  ///< m, handle position in M
  Eigen::Vector3d v_MH = Eigen::Vector3d::Zero();  ///< m/s, handle velocity in M (the driver's estimate)
  std::uint32_t buttons = 0;                       ///< HapticButton bits held
};

/// A live device behind one interface.
class HapticDriver {
 public:
  virtual ~HapticDriver() = default;
  /// Short name for the dashboard and the log ("ros2", "evdev /dev/input/event3", "browser").
  virtual std::string_view name() const noexcept = 0;
  /// Force, stiffness and damping limits and the workspace of p_MH; constant for the driver's lifetime.
  virtual const HapticDeviceLimits& limits() const noexcept = 0;
  /// False for input-only devices (a 3-D mouse, a joystick, the browser): the loop shows the felt force instead.
  virtual bool renders_force() const noexcept = 0;
  /// The newest reading. noexcept, no allocation.
  virtual HapticDriverStatus Read(HapticDriverReading& reading) noexcept = 0;
  /// Commands the actuator force f_M (N, in M), already limited by the loop to limits(); input-only devices ignore
  /// it. noexcept, no allocation.
  virtual void WriteForce(const Eigen::Vector3d& f_M) noexcept = 0;
};

}  // namespace nanoteleop::teleop
