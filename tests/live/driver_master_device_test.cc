#include "live/driver_master_device.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"

namespace nanoteleop::live {
namespace {

// A scripted device: each Read returns the next scripted reading and status (the last one repeats); every force
// written is kept.
class ScriptedDriver final : public teleop::HapticDriver {
 public:
  struct Step {
    teleop::HapticDriverReading reading;
    teleop::HapticDriverStatus status = teleop::HapticDriverStatus::kOk;
  };
  ScriptedDriver(std::vector<Step> steps, bool renders) : steps_(std::move(steps)), renders_(renders) {
    limits_.peak_force = 2.0;
    limits_.continuous_force = 1.0;
    limits_.max_stiffness = 500.0;
  }
  std::string_view name() const noexcept override { return "scripted"; }
  const teleop::HapticDeviceLimits& limits() const noexcept override { return limits_; }
  bool renders_force() const noexcept override { return renders_; }
  teleop::HapticDriverStatus Read(teleop::HapticDriverReading& reading) noexcept override {
    const Step& step = steps_[std::min(next_, steps_.size() - 1)];
    ++next_;
    reading = step.reading;
    return step.status;
  }
  void WriteForce(const Eigen::Vector3d& f_M) noexcept override { written.push_back(f_M); }

  std::vector<Eigen::Vector3d> written;
  teleop::HapticDeviceLimits limits_;

 private:
  std::vector<Step> steps_;
  std::size_t next_ = 0;
  bool renders_;
};

ScriptedDriver::Step Held(const Eigen::Vector3d& p, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  ScriptedDriver::Step step;
  step.reading.p_MH = p;
  step.reading.v_MH = v;
  step.reading.buttons = teleop::kButtonPrimary;
  return step;
}

constexpr double kT = 1e-3;

TEST(DriverMasterDeviceTest, TheHandleIsWhereTheDriverSaysAndTheForceIsWritten) {
  ScriptedDriver driver({Held({0.01, 0.0, 0.0}), Held({0.011, 0.0, 0.0}, {1.0, 0.0, 0.0})}, true);
  DriverMasterDevice device(driver, kT);
  EXPECT_EQ(device.handle().p_MH, Eigen::Vector3d(0.01, 0.0, 0.0));  // read at construction
  const teleop::MasterDeviceStatus status = device.Step(Eigen::Vector3d(5.0, 5.0, 5.0), Eigen::Vector3d(0.0, 0.0, 1.5));
  EXPECT_EQ(status.code, 0);
  ASSERT_EQ(driver.written.size(), 1u);
  EXPECT_EQ(driver.written[0], Eigen::Vector3d(0.0, 0.0, 1.5));  // the operator model's force is not used
  EXPECT_EQ(device.handle().f_a_M, Eigen::Vector3d(0.0, 0.0, 1.5));
  EXPECT_EQ(device.handle().p_MH, Eigen::Vector3d(0.011, 0.0, 0.0));
  EXPECT_EQ(device.handle().measured_p_MH, device.handle().p_MH);
  EXPECT_EQ(device.handle().velocity_estimate, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(device.handle().a_MH.x(), 1.0 / kT);
}

TEST(DriverMasterDeviceTest, TheForceIsScaledDownToThePeakKeepingItsDirection) {
  ScriptedDriver driver({Held(Eigen::Vector3d::Zero())}, true);
  DriverMasterDevice device(driver, kT);
  const teleop::MasterDeviceStatus status = device.Step(Eigen::Vector3d::Zero(), Eigen::Vector3d(3.0, 0.0, 4.0));
  EXPECT_EQ(status.code, static_cast<int>(DriverDeviceStatus::kForceLimited));
  EXPECT_TRUE(status.force_saturated);
  EXPECT_NEAR(driver.written[0].x(), 1.2, 1e-15);  // 5 N → 2 N along (0.6, 0, 0.8)
  EXPECT_NEAR(driver.written[0].z(), 1.6, 1e-15);
}

TEST(DriverMasterDeviceTest, NoForceWithoutTheDeadManOrFromAFailedOrRunawayDevice) {
  ScriptedDriver::Step released = Held(Eigen::Vector3d::Zero());
  released.reading.buttons = 0;
  ScriptedDriver::Step gone = Held(Eigen::Vector3d::Zero());
  gone.status = teleop::HapticDriverStatus::kDisconnected;
  ScriptedDriver::Step fault = Held(Eigen::Vector3d::Zero());
  fault.status = teleop::HapticDriverStatus::kFault;
  const ScriptedDriver::Step fast = Held(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 2.0, 0.0));
  ScriptedDriver driver({released, gone, fault, fast, Held(Eigen::Vector3d::Zero())}, true);
  DriverMasterDevice device(driver, kT, 1.0);
  const Eigen::Vector3d f(0.0, 0.0, 1.0);
  EXPECT_FALSE(device.dead_man_held());
  EXPECT_EQ(device.Step(f, f).code, static_cast<int>(DriverDeviceStatus::kDeadManReleased));
  EXPECT_FALSE(device.device_ok());
  EXPECT_EQ(device.Step(f, f).code, static_cast<int>(DriverDeviceStatus::kDisconnected));
  EXPECT_EQ(device.Step(f, f).code, static_cast<int>(DriverDeviceStatus::kFault));
  EXPECT_EQ(device.Step(f, f).code, static_cast<int>(DriverDeviceStatus::kOverspeed));
  EXPECT_EQ(device.Step(f, f).code, 0);
  ASSERT_EQ(driver.written.size(), 5u);
  for (int n = 0; n < 4; ++n) EXPECT_EQ(driver.written[static_cast<std::size_t>(n)], Eigen::Vector3d::Zero()) << n;
  EXPECT_EQ(driver.written[4], f);
}

TEST(DriverMasterDeviceTest, AnInputOnlyDeviceAppliesNoForce) {
  ScriptedDriver driver({Held(Eigen::Vector3d::Zero())}, false);
  DriverMasterDevice device(driver, kT);
  device.Step(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(device.handle().f_a_M, Eigen::Vector3d::Zero());
}

TEST(DriverMasterDeviceTest, ANonFiniteReadingKeepsTheLastHandleAndStopsTheForce) {
  ScriptedDriver driver({Held(Eigen::Vector3d(0.01, 0.0, 0.0)),
                         Held(Eigen::Vector3d(std::nan(""), 0.0, 0.0))},
                        true);
  DriverMasterDevice device(driver, kT);
  device.Step(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(device.handle().p_MH, Eigen::Vector3d(0.01, 0.0, 0.0));
  EXPECT_EQ(device.read_status(), teleop::HapticDriverStatus::kFault);
  EXPECT_EQ(device.Step(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 1.0)).code,
            static_cast<int>(DriverDeviceStatus::kFault));
}

std::string RefusalOf(const session::SessionParams& params, const teleop::HapticDeviceLimits& limits) {
  try {
    CheckDriverCanRender(params, limits);
  } catch (const common::ValidationError& e) {
    return e.what();
  }
  return "";
}

TEST(DriverMasterDeviceTest, RefusesAtLoadWhatTheDeviceCannotRenderStably) {
  session::SessionParams params;
  params.scaling.scale_factors.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(1e8);
  params.scaling.scale_factors.slave_meters_per_master_meter = Eigen::Vector3d::Constant(1e-6);
  params.slave.slave.cantilever.stiffness = 0.2;  // felt: 1e8 · 1e-6 · 0.2 = 20 N/m
  teleop::HapticDeviceLimits limits;
  limits.max_stiffness = 500.0;
  EXPECT_EQ(RefusalOf(params, limits), "");
  params.slave.slave.cantilever.stiffness = 40.0;  // 4000 N/m
  EXPECT_EQ(RefusalOf(params, limits),
            "scaling.force × scaling.position × cantilever.stiffness: the felt contact stiffness (4000 N/m) must be "
            "<= the device's max_stiffness (500 N/m): lower scaling.force or scaling.position");
  params.slave.slave.cantilever.stiffness = 0.2;
  params.controller.kind = teleop::ControllerKind::kVirtualCoupling;
  params.controller.virtual_coupling.coupling_stiffness = Eigen::Vector3d::Constant(800.0);
  EXPECT_EQ(RefusalOf(params, limits),
            "controller.coupling_stiffness (800 N/m) must be <= the device's max_stiffness (500 N/m)");
  params.controller.kind = teleop::ControllerKind::kForceReflecting;
  params.loop_rate_hz = 2000.0;
  EXPECT_EQ(RefusalOf(params, limits), "loop.rate (2 kHz) must be <= the device's servo rate (1 kHz)");
}

}  // namespace
}  // namespace nanoteleop::live
