// The master side's device seam (session/master_side.h, teleop/master_device.h): the session drives whichever
// teleop::MasterDevice it is given, and builds the simulated one of params.master.device with the arm mass lumped.
#include "session/master_side.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <variant>

#include "common/validation.h"
#include "session/session.h"
#include "session/touch_scenario.h"

namespace nanoteleop::session {
namespace {

using Eigen::Vector3d;

constexpr double kTimeStep = 1e-3;
constexpr std::int32_t kSaturatedCode = 5;  // the scripted handle's own status value for a saturated tick

// A scripted operator holding the handle rigidly: the handle follows x(t) = (A·sin ωt, A·(1 − cos ωt), v_z·t)
// whatever the forces (a position source), with an ideal encoder and the exact velocity as its estimate. It applies
// the actuator command unlimited, records the last forces it was given and reports every 10th tick as saturated.
class ScriptedHandle final : public teleop::MasterDevice {
 public:
  static constexpr double kAmplitude = 3e-3;  // m: 30 nm at the tip with α_p = 1e-5
  static constexpr double kOmega = 2.0 * std::numbers::pi * 2.0;  // rad/s
  static constexpr double kRiseSpeed = 20e-3;  // m/s along +z, away from the sample: 20 nm/s at the tip

  static Vector3d Position(double t) {
    return Vector3d(kAmplitude * std::sin(kOmega * t), kAmplitude * (1.0 - std::cos(kOmega * t)), kRiseSpeed * t);
  }
  static Vector3d Velocity(double t) {
    return Vector3d(kAmplitude * kOmega * std::cos(kOmega * t), kAmplitude * kOmega * std::sin(kOmega * t),
                    kRiseSpeed);
  }

  ScriptedHandle() { Place(0); }

  teleop::MasterDeviceStatus Step(const Vector3d& f_h_M, const Vector3d& f_a_command_M) noexcept override {
    f_h_received = f_h_M;
    f_a_received = f_a_command_M;
    ++ticks_;
    Place(ticks_);
    handle_.f_a_M = f_a_command_M;
    const bool saturated = ticks_ % 10 == 0;
    return {saturated ? kSaturatedCode : 0, saturated};
  }
  const teleop::HapticDevice3State& handle() const noexcept override { return handle_; }

  Vector3d f_h_received = Vector3d::Zero();
  Vector3d f_a_received = Vector3d::Zero();

 private:
  void Place(long tick) {
    const double t = static_cast<double>(tick) * kTimeStep;
    handle_.p_MH = handle_.measured_p_MH = Position(t);
    handle_.v_MH = handle_.velocity_estimate = Velocity(t);
    handle_.a_MH = Vector3d(-kOmega * kOmega * kAmplitude * std::sin(kOmega * t),
                            kOmega * kOmega * kAmplitude * std::cos(kOmega * t), 0.0);
  }

  long ticks_ = 0;
  teleop::HapticDevice3State handle_;
};

// The reference touch session (docs/models.md §12) with the handle starting at the origin of M, no clutch, an ideal
// XY stage and the tip 5 nm above the sample, moving away from it (no contact, no jump): 0.5 s.
SessionParams ScriptedParams() {
  SessionParams p = MakeTouchSessionParams();
  p.master.clutch.clear();
  p.intention = teleop::IntentionScript(Vector3d::Zero());
  p.intention.Hold(0.5);
  p.slave.lateral_stage = LateralStageModel::kIdeal;
  return p;
}

// The slave is commanded to p_ST0 + α_p∘x(t_n): the measurement of master tick n is the handle at the start of the
// tick, x(n·T), and o_S = p_ST0 − α_p∘x(0) = p_ST0. The ideal stage and the quasi-static slave's ideal Z piezo reach
// the reference at the end of the tick up to the rounding of the sub-step ramp prev + (ref − prev)·1: ≤ 2 ulps of
// the larger of the two, here |p| ≤ 5e-9 + 1e-5·6e-3 m.
TEST(MasterSideDeviceTest, AScriptedDeviceDrivesTheSessionAndTheSlaveFollowsAlphaPTimesTheHandle) {
  const SessionParams params = ScriptedParams();
  auto device = std::make_unique<ScriptedHandle>();
  const ScriptedHandle* handle = device.get();
  Session session(params, std::move(device));
  EXPECT_EQ(&session.master().device(), handle);
  const Vector3d alpha_p = params.scaling.scale_factors.slave_meters_per_master_meter;
  const double tolerance = 2.0 * std::numeric_limits<double>::epsilon() * (5e-9 + 1e-5 * 6e-3);
  std::uint64_t saturated = 0;
  while (!session.finished()) {
    const SessionSample& s = session.Step();
    const double t = static_cast<double>(s.sequence) * kTimeStep;
    const Vector3d expected = params.initial_p_ST + alpha_p.cwiseProduct(ScriptedHandle::Position(t));
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(s.p_ST_reference[i], expected[i]) << "tick " << s.sequence << " axis " << i;
      ASSERT_NEAR(s.p_ST[i], expected[i], tolerance) << "tick " << s.sequence << " axis " << i;
      // The sample reports the device: its handle after the step, the force it applied, the hand force it got.
      ASSERT_EQ(s.p_MH[i], ScriptedHandle::Position(static_cast<double>(s.sequence + 1) * kTimeStep)[i]) << "tick " << s.sequence;
      ASSERT_EQ(s.f_H_M[i], handle->f_a_received[i]) << "tick " << s.sequence;
      ASSERT_EQ(s.f_operator_drive[i], handle->f_h_received[i]) << "tick " << s.sequence;
    }
    ASSERT_FALSE(s.in_contact);
    const bool saturated_tick = (s.sequence + 1) % 10 == 0;
    ASSERT_EQ(s.device_status, saturated_tick ? kSaturatedCode : 0) << "tick " << s.sequence;
    saturated += saturated_tick ? 1 : 0;
  }
  EXPECT_EQ(session.summary().num_ticks, 500u);
  EXPECT_EQ(session.summary().device_saturated_ticks, saturated);
  EXPECT_EQ(saturated, 50u);
}

// The simulated device handed in explicitly is the one the session builds itself: the runs are bit for bit equal.
TEST(MasterSideDeviceTest, TheSimulatedDeviceGivenExplicitlyReproducesTheSessionBitForBit) {
  SessionParams params = MakeTouchSessionParams();
  params.duration_s = 4.0;  // through the jump-in, the press and the first retraction
  for (const teleop::SimulatedMasterDeviceParams& device :
       {teleop::SimulatedMasterDeviceParams{teleop::HapticDevice3Params{}},
        teleop::SimulatedMasterDeviceParams{teleop::PhantomDeviceParams{}}}) {
    params.master.device = device;
    Session built(params);
    Session given(params, MakeSessionMasterDevice(params));
    while (!built.finished()) {
      const SessionSample& a = built.Step();
      const SessionSample& b = given.Step();
      ASSERT_EQ(a.p_MH, b.p_MH) << a.sequence;
      ASSERT_EQ(a.f_H_M, b.f_H_M) << a.sequence;
      ASSERT_EQ(a.f_operator_drive, b.f_operator_drive) << a.sequence;
      ASSERT_EQ(a.p_ST, b.p_ST) << a.sequence;
      ASSERT_EQ(a.f_T_S_measured, b.f_T_S_measured) << a.sequence;
      ASSERT_EQ(a.energy_observed_J, b.energy_observed_J) << a.sequence;
      ASSERT_EQ(a.device_status, b.device_status) << a.sequence;
    }
    EXPECT_TRUE(given.finished());
    EXPECT_TRUE(built.summary().jump_in_detected);
  }
}

// With the arm mass lumped the simulated device integrates m_m + m_a (§12: 0.1 kg + 0.1 kg), else m_m alone.
TEST(MasterSideDeviceTest, TheSessionDeviceCarriesTheArmMassWhenLumped) {
  SessionParams params = MakeTouchSessionParams();
  const Vector3d p0 = params.intention.Sample(0.0).position;
  const Vector3d f_h(0.1, -0.2, 0.3);
  const Vector3d f_a(0.0, 0.0, -0.5);
  for (const bool lump : {true, false}) {
    params.master.lump_arm_mass = lump;
    teleop::HapticDevice3Params expected = std::get<teleop::HapticDevice3Params>(params.master.device);
    expected.mass = lump ? 0.2 : 0.1;
    const teleop::HapticDevice3 reference(expected, kTimeStep);
    teleop::HapticDevice3State state = reference.MakeState(p0);
    const std::unique_ptr<teleop::MasterDevice> device = MakeSessionMasterDevice(params);
    for (int k = 0; k < 100; ++k) {
      reference.Step(f_h, f_a, &state);
      device->Step(f_h, f_a);
    }
    EXPECT_EQ(device->handle().p_MH, state.p_MH) << "lump " << lump;
    EXPECT_EQ(device->handle().v_MH, state.v_MH) << "lump " << lump;
  }
  params.master.lump_arm_mass = true;
  params.master.device = teleop::PhantomDeviceParams{};
  teleop::PhantomDeviceParams expected;
  expected.cartesian.mass = 0.2;
  const teleop::PhantomDevice reference(expected, kTimeStep);
  teleop::PhantomDeviceState state = reference.MakeState(p0);
  const std::unique_ptr<teleop::MasterDevice> device = MakeSessionMasterDevice(params);
  ASSERT_NE(dynamic_cast<const teleop::PhantomMasterDevice*>(device.get()), nullptr);
  for (int k = 0; k < 100; ++k) {
    reference.Step(f_h, f_a, &state);
    device->Step(f_h, f_a);
  }
  EXPECT_EQ(device->handle().p_MH, state.cartesian.p_MH);
}

TEST(MasterSideDeviceTest, ANullDeviceIsRefused) {
  try {
    Session session(ScriptedParams(), std::unique_ptr<teleop::MasterDevice>{});
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "session.master.device (null) must be a device");
  }
}

}  // namespace
}  // namespace nanoteleop::session

namespace nanoteleop::session {
namespace {

// --- the device's control mode (teleop/master_control.h, docs/models.md §10.1) --------------------------------------

// rms of the hand force along z over the free approach (0.2 … 1.0 s of the touch script: hold, then the 0.8 s
// approach above the surface), N.
double FreeMotionHandForceRms(const SessionParams& params) {
  double sum = 0.0;
  int n = 0;
  Session session(params, nullptr, [&](const SessionSample& s) {
    if (s.time_s > 0.25 && s.time_s < 0.95) {
      sum += s.f_human[2] * s.f_human[2];
      ++n;
    }
  });
  session.Run(1000);
  return std::sqrt(sum / n);
}

TEST(MasterControlModeInSession, ClosedLoopImpedanceWithZeroGainIsOpenLoop) {
  SessionParams open = MakeTouchSessionParams();
  SessionParams closed = open;
  closed.master.handle_force_sensor = true;
  closed.master.control.mode = teleop::MasterControlMode::kClosedLoopImpedance;
  closed.master.control.force_gain = 0.0;
  Session a(open), b(closed);
  for (int i = 0; i < 3000; ++i) {
    const SessionSample& x = a.Step();
    const SessionSample& y = b.Step();
    ASSERT_EQ(x.f_H_M, y.f_H_M) << i;  // f_A = f_D + 0·(f_D + f_H) = f_D
    ASSERT_EQ(x.p_MH, y.p_MH) << i;
  }
}

TEST(MasterControlModeInSession, ClosedLoopImpedanceDividesTheFreeMotionHandForceByOnePlusTheGain) {
  // §10.1: (m_d·ẍ + b_d·ẋ)/(1 + K_F) = f_H + f_D, so in free space (f_D = 0) the hand force needed for the same
  // motion falls by 1/(1 + K_F). The display force is not reduced: the servo's virtual damping b_v is felt in full
  // (f_D = −b_v·v), and so is the van der Waals pull on the tip a few nm above the sample (α_f·24 pN ≈ 2 mN at
  // α_f = 1e8, as large as the device's own m_d·ẍ + b_d·ẋ of this slow approach). Both are switched off here (b_v = 0,
  // α_f = 100) to isolate the device's inertia and damping. The operator tracks the same intention, so its motion
  // changes a little with the lighter handle, so the ratio is not exact: measured within 0.3 % for K_F = 0.5 … 1.5
  // (tolerance 1 %).
  SessionParams open = MakeTouchSessionParams();
  open.controller.force_reflecting.virtual_damping.setZero();
  open.scaling.scale_factors.master_newtons_per_tip_newton.setConstant(100.0);
  const double open_rms = FreeMotionHandForceRms(open);
  ASSERT_GT(open_rms, 0.0);
  for (const double gain : {0.5, 1.0, 1.5}) {
    SessionParams closed = open;
    closed.master.handle_force_sensor = true;
    closed.master.control.mode = teleop::MasterControlMode::kClosedLoopImpedance;
    closed.master.control.force_gain = gain;
    EXPECT_NEAR(FreeMotionHandForceRms(closed) / open_rms, 1.0 / (1.0 + gain), 0.01 / (1.0 + gain)) << gain;
  }
}

TEST(MasterControlModeInSession, ClosedLoopImpedanceBeyondItsSampledBoundDiverges) {
  // The handle force sensor reads the hand force including the arm's inertial reaction −m_a·ẍ of the previous
  // tick, so f_A = K_F·(f_D + f_H) is a sampled acceleration feedback whose pole is −K_F·m_a/(m_d + m_a): unstable
  // for K_F > (m_d + m_a)/m_a = 2 with the touch's 0.1 kg device and 0.1 kg arm. At K_F = 4 (pole −2) the free
  // approach diverges into the device's 3 N limit; the open loop holds the hand force at mN.
  const SessionParams open = MakeTouchSessionParams();
  SessionParams closed = open;
  closed.master.handle_force_sensor = true;
  closed.master.control.mode = teleop::MasterControlMode::kClosedLoopImpedance;
  closed.master.control.force_gain = 4.0;
  const double open_rms = FreeMotionHandForceRms(open);
  EXPECT_LT(open_rms, 0.01);
  EXPECT_GT(FreeMotionHandForceRms(closed), 100.0 * open_rms);
}

TEST(MasterControlModeInSession, AdmittanceRunsTheVirtualDynamics) {
  // Admittance: the handle follows the virtual mass–damper driven by the hand force, through the stiff inner loop.
  // With a heavier virtual damping the same operator moves the handle less far over the approach.
  SessionParams light = MakeTouchSessionParams();
  light.master.handle_force_sensor = true;
  light.master.control.mode = teleop::MasterControlMode::kClosedLoopAdmittance;
  light.master.control.virtual_mass = 0.05;
  light.master.control.virtual_damping = 1.0;
  light.master.control.inner_stiffness = 5000.0;
  light.master.control.inner_damping = 2.0;
  SessionParams heavy = light;
  heavy.master.control.virtual_damping = 20.0;
  const auto travel = [](const SessionParams& params) {
    Session session(params);
    const double z0 = session.Step().p_MH[2];
    double z = z0;
    for (int i = 1; i < 1000; ++i) z = session.Step().p_MH[2];
    return z0 - z;  // the approach moves the handle down
  };
  const double light_travel = travel(light), heavy_travel = travel(heavy);
  EXPECT_GT(light_travel, 0.0);
  EXPECT_LT(heavy_travel, light_travel);
}

TEST(MasterControlModeInSession, ClosedLoopModesNeedTheHandleForceSensor) {
  SessionParams params = MakeTouchSessionParams();
  params.master.control.mode = teleop::MasterControlMode::kClosedLoopAdmittance;
  try {
    params.ValidateOrThrow();
    FAIL() << "no error";
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(),
                 "session.master.handle_force_sensor (0) must be on for master.control.mode = closed_loop_admittance (a "
                 "closed-loop mode reads the hand force)");
  }
}

}  // namespace
}  // namespace nanoteleop::session
