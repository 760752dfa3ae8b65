#pragma once
/// A physical device (teleop::HapticDriver, teleop/haptic_driver.h) as the master device of a session
/// (teleop::MasterDevice, teleop/master_device.h), so session::MasterSide drives a person's device exactly as it
/// drives the simulated one (docs/live.md "Devices"). There is no operator model behind it: the person is the
/// operator, and the handle is where the driver says it is.
///
/// Per tick MasterSide reads `handle()` (the reading of the previous Step, the construction's before the first) and
/// calls `Step(F_h, F_a,cmd)`; F_h (the operator model's force) is ignored. Step limits the command, writes it, then
/// reads the device for the next tick:
///   1. the force: zero when the dead-man (kButtonPrimary) is released, the last read was kDisconnected or kFault,
///      or the handle moves faster than `max_speed_m_per_s` (a runaway handle); else F_a,cmd scaled down, direction
///      kept, to |F| ≤ limits().peak_force;
///   2. driver.WriteForce(F) — an input-only device (renders_force() false) is still given it (it ignores it), and
///      handle().f_a_M is 0 for it, so the log's felt force is what was applied;
///   3. driver.Read: p_MH, v_MH as the driver measured them; a_MH = Δv/T; measured_p_MH = p_MH and
///      velocity_estimate = v_MH (the driver's own estimate).
/// Frames and signs of teleop/haptic_driver.h (M, z away from the sample). Units: m, m/s, m/s², N, s.
/// Stiffness: `CheckDriverCanRender` refuses at load a session whose rendered stiffness exceeds the device's.
/// Step is noexcept and allocates nothing; construction reads the device once.

#include <cstdint>

#include <Eigen/Core>

#include "session/session_params.h"
#include "teleop/haptic_driver.h"
#include "teleop/master_device.h"

namespace nanoteleop::live {

/// MasterDeviceStatus::code of a DriverMasterDevice step.
enum class DriverDeviceStatus : std::int32_t {
  kOk = 0,
  kForceLimited = 1,     ///< the command was scaled down to the peak force
  kDeadManReleased = 2,  ///< kButtonPrimary released: no force
  kDisconnected = 3,     ///< the driver reports kDisconnected: no force
  kFault = 4,            ///< the driver reports kFault: no force
  kOverspeed = 5,        ///< |v_MH| above max_speed_m_per_s: no force
};

class DriverMasterDevice final : public teleop::MasterDevice {
 public:
  /// `driver` (not owned) must outlive the device. `time_step` s, > 0; `max_speed_m_per_s` > 0. Throws
  /// common::ValidationError.
  DriverMasterDevice(teleop::HapticDriver& driver, double time_step, double max_speed_m_per_s = 1.0);

  teleop::MasterDeviceStatus Step(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M) noexcept override;
  const teleop::HapticDevice3State& handle() const noexcept override { return state_; }

  /// The buttons and status of the newest reading.
  std::uint32_t buttons() const noexcept { return reading_.buttons; }
  teleop::HapticDriverStatus read_status() const noexcept { return read_status_; }
  /// The dead-man is held (kButtonPrimary).
  bool dead_man_held() const noexcept { return (reading_.buttons & teleop::kButtonPrimary) != 0u; }
  bool device_ok() const noexcept {
    return read_status_ == teleop::HapticDriverStatus::kOk || read_status_ == teleop::HapticDriverStatus::kStale;
  }
  const teleop::HapticDriver& driver() const noexcept { return driver_; }

 private:
  void TakeReading() noexcept;

  teleop::HapticDriver& driver_;
  const double time_step_;
  const double max_speed_m_per_s_;
  teleop::HapticDriverReading reading_{};
  teleop::HapticDriverStatus read_status_ = teleop::HapticDriverStatus::kOk;
  teleop::HapticDevice3State state_{};
};

/// Refuses (common::ValidationError, one line naming the scenario keys) a session the device cannot render
/// stably: a loop faster than the device's servo rate (loop.rate), a felt contact stiffness α_f·α_p·k_c above
/// limits.max_stiffness (scaling.force, scaling.position, cantilever.stiffness), or a controller whose own master
/// stiffness is above it (controller.coupling_stiffness, controller.master_pd_stiffness; position_position's K_m).
void CheckDriverCanRender(const session::SessionParams& params, const teleop::HapticDeviceLimits& limits);

}  // namespace nanoteleop::live
