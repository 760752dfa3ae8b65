#include "live/driver_master_device.h"

#include <string>

#include "common/error.h"
#include "common/validation.h"

namespace nanoteleop::live {

DriverMasterDevice::DriverMasterDevice(teleop::HapticDriver& driver, double time_step, double max_speed_m_per_s)
    : driver_(driver), time_step_(time_step), max_speed_m_per_s_(max_speed_m_per_s) {
  const common::Validator v("driver_master_device");
  v.Positive("time_step", time_step, "s");
  v.Positive("max_speed_m_per_s", max_speed_m_per_s, "m/s");
  driver_.limits().ValidateOrThrow();
  TakeReading();
  state_.a_MH.setZero();
}

void DriverMasterDevice::TakeReading() noexcept {
  const Eigen::Vector3d previous_v = state_.v_MH;
  read_status_ = driver_.Read(reading_);
  if (!reading_.p_MH.allFinite() || !reading_.v_MH.allFinite()) {
    read_status_ = teleop::HapticDriverStatus::kFault;  // keep the last finite handle
    return;
  }
  state_.p_MH = reading_.p_MH;
  state_.v_MH = reading_.v_MH;
  state_.a_MH = (reading_.v_MH - previous_v) / time_step_;
  state_.measured_p_MH = reading_.p_MH;
  state_.velocity_estimate = reading_.v_MH;
}

teleop::MasterDeviceStatus DriverMasterDevice::Step(const Eigen::Vector3d& /*f_h_M*/,
                                                    const Eigen::Vector3d& f_a_command_M) noexcept {
  teleop::MasterDeviceStatus status;
  Eigen::Vector3d force = f_a_command_M.allFinite() ? f_a_command_M : Eigen::Vector3d::Zero();
  const double peak = driver_.limits().peak_force;
  if (read_status_ == teleop::HapticDriverStatus::kDisconnected) {
    status.code = static_cast<std::int32_t>(DriverDeviceStatus::kDisconnected);
  } else if (read_status_ == teleop::HapticDriverStatus::kFault) {
    status.code = static_cast<std::int32_t>(DriverDeviceStatus::kFault);
  } else if (!dead_man_held()) {
    status.code = static_cast<std::int32_t>(DriverDeviceStatus::kDeadManReleased);
  } else if (state_.v_MH.norm() > max_speed_m_per_s_) {
    status.code = static_cast<std::int32_t>(DriverDeviceStatus::kOverspeed);
  } else if (force.norm() > peak) {
    force *= peak / force.norm();
    status.code = static_cast<std::int32_t>(DriverDeviceStatus::kForceLimited);
    status.force_saturated = true;
  }
  const bool renders = status.code == static_cast<std::int32_t>(DriverDeviceStatus::kOk) ||
                       status.code == static_cast<std::int32_t>(DriverDeviceStatus::kForceLimited);
  if (!renders) force.setZero();
  driver_.WriteForce(force);
  state_.f_a_M = driver_.renders_force() ? force : Eigen::Vector3d::Zero();
  TakeReading();
  return status;
}

void CheckDriverCanRender(const session::SessionParams& params, const teleop::HapticDeviceLimits& limits) {
  const std::string device = "the device's ";
  if (params.loop_rate_hz > limits.loop_rate) {
    throw common::ValidationError("loop.rate (" + common::FormatQuantity(params.loop_rate_hz, "Hz") +
                                  ") must be <= " + device + "servo rate (" +
                                  common::FormatQuantity(limits.loop_rate, "Hz") + ")");
  }
  const double felt = params.scaling.scale_factors.ImpedanceScale().z() * params.slave.slave.cantilever.stiffness;
  if (felt > limits.max_stiffness) {
    throw common::ValidationError(
        "scaling.force × scaling.position × cantilever.stiffness: the felt contact stiffness (" +
        common::FormatQuantity(felt, "N/m") + ") must be <= " + device + "max_stiffness (" +
        common::FormatQuantity(limits.max_stiffness, "N/m") + "): lower scaling.force or scaling.position");
  }
  const teleop::ControllerConfig& c = params.controller;
  struct Gain {
    teleop::ControllerKind kind;
    const char* key;
    double stiffness;
  };
  const Gain gains[] = {
      {teleop::ControllerKind::kPositionPosition, "controller.architecture = position_position: its master stiffness",
       c.position_position.master_stiffness.maxCoeff()},
      {teleop::ControllerKind::kFourChannel, "controller.master_pd_stiffness", c.four_channel.master_pd_stiffness.maxCoeff()},
      {teleop::ControllerKind::kVirtualCoupling, "controller.coupling_stiffness",
       c.virtual_coupling.coupling_stiffness.maxCoeff()},
  };
  for (const Gain& gain : gains) {
    if (c.kind == gain.kind && gain.stiffness > limits.max_stiffness) {
      throw common::ValidationError(std::string(gain.key) + " (" + common::FormatQuantity(gain.stiffness, "N/m") +
                                    ") must be <= " + device + "max_stiffness (" +
                                    common::FormatQuantity(limits.max_stiffness, "N/m") + ")");
    }
  }
}

}  // namespace nanoteleop::live
