#include "teleop/master_device.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "common/validation.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::teleop {
namespace {

using Eigen::Vector3d;

constexpr double kTimeStep = 1e-3;

// A hand force and an actuator command that swing past the 3 N default limit (|F_a| up to 4 N) every 100 ticks.
Vector3d HandForce(int k) { return Vector3d(0.2 * std::sin(0.03 * k), 0.1, -0.15 * std::cos(0.02 * k)); }
Vector3d ActuatorCommand(int k) { return Vector3d(4.0 * std::sin(0.0628 * k), 0.5, 1.0); }

// Through the interface the device computes exactly what HapticDevice3 computes on its own state, and reports
// HapticDevice3's status with kForceSaturated as the saturation flag.
TEST(MasterDeviceTest, CartesianDeviceStepsLikeHapticDevice3) {
  const HapticDevice3Params params;
  const Vector3d p0(0.01, -0.02, 0.03);
  std::unique_ptr<MasterDevice> device = std::make_unique<CartesianMasterDevice>(params, kTimeStep, p0);
  const HapticDevice3 reference(params, kTimeStep);
  HapticDevice3State expected = reference.MakeState(p0);
  int saturated = 0;
  for (int k = 0; k < 300; ++k) {
    const DeviceStatus status = reference.Step(HandForce(k), ActuatorCommand(k), &expected);
    const MasterDeviceStatus got = device->Step(HandForce(k), ActuatorCommand(k));
    ASSERT_EQ(got.code, static_cast<std::int32_t>(status)) << k;
    ASSERT_EQ(got.force_saturated, status == DeviceStatus::kForceSaturated) << k;
    saturated += got.force_saturated ? 1 : 0;
    const HapticDevice3State& handle = device->handle();
    ASSERT_EQ(handle.p_MH, expected.p_MH) << k;
    ASSERT_EQ(handle.v_MH, expected.v_MH) << k;
    ASSERT_EQ(handle.a_MH, expected.a_MH) << k;
    ASSERT_EQ(handle.measured_p_MH, expected.measured_p_MH) << k;
    ASSERT_EQ(handle.velocity_estimate, expected.velocity_estimate) << k;
    ASSERT_EQ(handle.f_a_M, expected.f_a_M) << k;
  }
  EXPECT_GT(saturated, 0);  // the command exceeded 3 N on some ticks
}

TEST(MasterDeviceTest, PhantomDeviceStepsLikePhantomDevice) {
  PhantomDeviceParams params;
  params.max_joint_torque = 0.2;  // the 4 N command needs more than 0.2 N·m at the 0.14 m links
  const Vector3d p0(0.0, 0.01, 0.02);
  PhantomMasterDevice device(params, kTimeStep, p0);
  const PhantomDevice reference(params, kTimeStep);
  PhantomDeviceState expected = reference.MakeState(p0);
  int saturated = 0;
  for (int k = 0; k < 300; ++k) {
    const PhantomDeviceStatus status = reference.Step(HandForce(k), ActuatorCommand(k), &expected);
    const MasterDeviceStatus got = device.Step(HandForce(k), ActuatorCommand(k));
    ASSERT_EQ(got.code, static_cast<std::int32_t>(status)) << k;
    ASSERT_EQ(got.force_saturated, status == PhantomDeviceStatus::kTorqueSaturated) << k;
    saturated += got.force_saturated ? 1 : 0;
    ASSERT_EQ(device.handle().p_MH, expected.cartesian.p_MH) << k;
    ASSERT_EQ(device.handle().measured_p_MH, expected.cartesian.measured_p_MH) << k;
    ASSERT_EQ(device.handle().velocity_estimate, expected.cartesian.velocity_estimate) << k;
    ASSERT_EQ(device.handle().f_a_M, expected.cartesian.f_a_M) << k;
    ASSERT_EQ(device.state().q_measured, expected.q_measured) << k;
    ASSERT_EQ(device.state().joint_torques, expected.joint_torques) << k;
  }
  EXPECT_GT(saturated, 0);
}

TEST(MasterDeviceTest, TheHeldAlternativeChoosesTheDevice) {
  const Vector3d p0(0.0, 0.0, 0.03);
  const std::unique_ptr<MasterDevice> cartesian = MakeSimulatedMasterDevice(HapticDevice3Params{}, kTimeStep, p0);
  const std::unique_ptr<MasterDevice> phantom = MakeSimulatedMasterDevice(PhantomDeviceParams{}, kTimeStep, p0);
  EXPECT_NE(dynamic_cast<const CartesianMasterDevice*>(cartesian.get()), nullptr);
  EXPECT_NE(dynamic_cast<const PhantomMasterDevice*>(phantom.get()), nullptr);
  // Both at rest at p0, each measuring it with its own encoders: the Cartesian one quantises p (Δ = 55 µm), the
  // Phantom measures through its quantised joint angles.
  for (const MasterDevice* device : {cartesian.get(), phantom.get()}) {
    EXPECT_EQ(device->handle().p_MH, p0);
    EXPECT_EQ(device->handle().v_MH, Vector3d::Zero());
    EXPECT_EQ(device->handle().f_a_M, Vector3d::Zero());
  }
  EXPECT_EQ(cartesian->handle().measured_p_MH, Vector3d(0.0, 0.0, 55e-6 * std::round(0.03 / 55e-6)));
  EXPECT_EQ(phantom->handle().measured_p_MH,
            PhantomDevice(PhantomDeviceParams{}, kTimeStep).MakeState(p0).cartesian.measured_p_MH);
  EXPECT_NE(phantom->handle().measured_p_MH, cartesian->handle().measured_p_MH);
}

TEST(MasterDeviceTest, ValidationIsTheDevicesOwn) {
  PhantomDeviceParams phantom;
  phantom.max_joint_torque = 0.0;
  try {
    ValidateOrThrow(SimulatedMasterDeviceParams{phantom});
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "phantom_device.max_joint_torque (0 N·m) must be > 0");
  }
  HapticDevice3Params cartesian;
  cartesian.max_force = 0.0;
  try {
    MakeSimulatedMasterDevice(cartesian, kTimeStep, Vector3d::Zero());
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "haptic_device3.max_force (0 N) must be > 0");
  }
  EXPECT_NO_THROW(ValidateOrThrow(SimulatedMasterDeviceParams{}));
  EXPECT_THROW(MakeSimulatedMasterDevice(HapticDevice3Params{}, 0.0, Vector3d::Zero()), common::ValidationError);
}

TEST(MasterDeviceTest, StepDoesNotAllocate) {
  const std::unique_ptr<MasterDevice> cartesian =
      MakeSimulatedMasterDevice(HapticDevice3Params{}, kTimeStep, Vector3d::Zero());
  const std::unique_ptr<MasterDevice> phantom =
      MakeSimulatedMasterDevice(PhantomDeviceParams{}, kTimeStep, Vector3d(0.0, 0.0, 0.02));
  const long before = testing::g_allocation_count.load();
  for (int k = 0; k < 1000; ++k) {
    cartesian->Step(HandForce(k), ActuatorCommand(k));
    phantom->Step(HandForce(k), ActuatorCommand(k));
  }
  EXPECT_EQ(testing::g_allocation_count.load(), before);
}

}  // namespace
}  // namespace nanoteleop::teleop
