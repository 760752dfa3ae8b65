#pragma once
/// The master device as a control loop drives it: one interface for whichever device sits under the hand — the
/// simulated Cartesian point mass (teleop/haptic_device.h), the simulated Phantom (teleop/phantom_device.h), a
/// test's scripted handle, later a hardware driver — so the loop (session/master_side.h) steps "the device" without
/// knowing which one it is.
///
/// Per tick the loop reads `handle()` (true p_MH, v_MH, a_MH for the operator model; measured_p_MH and
/// velocity_estimate for the controller), then calls `Step(F_h, F_a,cmd)` once: the device integrates over one tick
/// with both forces held, updates the handle state and returns its status. `handle().f_a_M` is the actuator force
/// actually applied (after the device's force or torque limit).
/// Frames and signs of teleop/haptic_device.h: p, F_h, F_a in M, z away from the sample. Units: SI (m, m/s, m/s², N).
/// As for the controllers (teleop/controller.h), the device models are constant and their state is a separate
/// struct; a MasterDevice is one model plus its state. `Step` is noexcept and never allocates or throws;
/// construction validates (common::ValidationError) and is the only place that allocates.

#include <cstdint>
#include <memory>
#include <variant>

#include <Eigen/Core>

#include "teleop/haptic_device.h"
#include "teleop/phantom_device.h"

namespace nanoteleop::teleop {

/// What one Step did.
struct MasterDeviceStatus {
  std::int32_t code = 0;         ///< the device's own status value (DeviceStatus, PhantomDeviceStatus, …); 0 = ok
  bool force_saturated = false;  ///< the actuator command was limited (force or joint-torque saturation)
};

/// One master device (model plus state) behind one interface.
class MasterDevice {
 public:
  virtual ~MasterDevice() = default;
  /// One tick with the hand force F_h and the actuator command F_a,cmd (N, in M). noexcept, no allocation.
  virtual MasterDeviceStatus Step(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M) noexcept = 0;
  /// The handle after the last Step (at rest at the start position before the first); the reference stays valid
  /// for the device's lifetime.
  virtual const HapticDevice3State& handle() const noexcept = 0;
};

/// HapticDevice3: the 3-DOF Cartesian point mass with a Cartesian encoder.
class CartesianMasterDevice final : public MasterDevice {
 public:
  /// At rest at p_MH (m, in M). Throws common::ValidationError ("haptic_device3.…").
  CartesianMasterDevice(const HapticDevice3Params& params, double time_step, const Eigen::Vector3d& p_MH);
  /// code = DeviceStatus; force_saturated = kForceSaturated (kAtEndStop takes precedence, as in HapticDevice3).
  MasterDeviceStatus Step(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M) noexcept override;
  const HapticDevice3State& handle() const noexcept override { return state_; }

 private:
  const HapticDevice3 device_;
  HapticDevice3State state_;
};

/// PhantomDevice: the Cartesian dynamics seen through the Phantom's joints (torque limit, joint encoders).
class PhantomMasterDevice final : public MasterDevice {
 public:
  /// At rest at p_MH (m, in M). Throws common::ValidationError ("phantom_device.…", "haptic_device3.…").
  PhantomMasterDevice(const PhantomDeviceParams& params, double time_step, const Eigen::Vector3d& p_MH);
  /// code = PhantomDeviceStatus; force_saturated = kTorqueSaturated (joint torque or the Cartesian force limit).
  MasterDeviceStatus Step(const Eigen::Vector3d& f_h_M, const Eigen::Vector3d& f_a_command_M) noexcept override;
  const HapticDevice3State& handle() const noexcept override { return state_.cartesian; }
  /// Joint angles (true and measured) and torques of the last Step.
  const PhantomDeviceState& state() const noexcept { return state_; }

 private:
  const PhantomDevice device_;
  PhantomDeviceState state_;
};

/// The simulated devices a scenario can choose: the alternative held is the device.
using SimulatedMasterDeviceParams = std::variant<HapticDevice3Params, PhantomDeviceParams>;

/// Validates the held alternative (its own messages). Throws common::ValidationError.
void ValidateOrThrow(const SimulatedMasterDeviceParams& params);

/// The held alternative's device, at rest at p_MH (m, in M), stepping `time_step` (s, > 0) per tick.
std::unique_ptr<MasterDevice> MakeSimulatedMasterDevice(const SimulatedMasterDeviceParams& params, double time_step,
                                                        const Eigen::Vector3d& p_MH);

}  // namespace nanoteleop::teleop
