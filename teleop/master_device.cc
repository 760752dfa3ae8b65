#include "teleop/master_device.h"

namespace nanoteleop::teleop {

CartesianMasterDevice::CartesianMasterDevice(const HapticDevice3Params& params, double time_step,
                                             const Eigen::Vector3d& p_MH)
    : device_(params, time_step), state_(device_.MakeState(p_MH)) {}

MasterDeviceStatus CartesianMasterDevice::Step(const Eigen::Vector3d& f_h_M,
                                               const Eigen::Vector3d& f_a_command_M) noexcept {
  const DeviceStatus status = device_.Step(f_h_M, f_a_command_M, &state_);
  return {static_cast<std::int32_t>(status), status == DeviceStatus::kForceSaturated};
}

PhantomMasterDevice::PhantomMasterDevice(const PhantomDeviceParams& params, double time_step,
                                         const Eigen::Vector3d& p_MH)
    : device_(params, time_step), state_(device_.MakeState(p_MH)) {}

MasterDeviceStatus PhantomMasterDevice::Step(const Eigen::Vector3d& f_h_M,
                                             const Eigen::Vector3d& f_a_command_M) noexcept {
  const PhantomDeviceStatus status = device_.Step(f_h_M, f_a_command_M, &state_);
  return {static_cast<std::int32_t>(status), status == PhantomDeviceStatus::kTorqueSaturated};
}

void ValidateOrThrow(const SimulatedMasterDeviceParams& params) {
  std::visit([](const auto& alternative) { alternative.ValidateOrThrow(); }, params);
}

std::unique_ptr<MasterDevice> MakeSimulatedMasterDevice(const SimulatedMasterDeviceParams& params, double time_step,
                                                        const Eigen::Vector3d& p_MH) {
  struct Make {
    double time_step;
    const Eigen::Vector3d& p_MH;
    std::unique_ptr<MasterDevice> operator()(const HapticDevice3Params& p) const {
      return std::make_unique<CartesianMasterDevice>(p, time_step, p_MH);
    }
    std::unique_ptr<MasterDevice> operator()(const PhantomDeviceParams& p) const {
      return std::make_unique<PhantomMasterDevice>(p, time_step, p_MH);
    }
  };
  return std::visit(Make{time_step, p_MH}, params);
}

}  // namespace nanoteleop::teleop
