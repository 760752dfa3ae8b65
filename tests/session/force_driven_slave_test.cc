// The force-driven slave of session/slave_side.h (step 2b): the piezo stage under force control with the cantilever
// deflection as its force sensor, m_s·v̇ + b_s·v = K_s·(p_ref − p) + B_s·(v_ref − v) + f_ff + f_T_S. A press held on
// the contact against the closed forms of its equilibrium, the limit, and the real-time contract.
#include "session/slave_side.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contact/contact_stiffness.h"
#include "session/session.h"
#include "session/touch_scenario.h"
#include "teleop/transport.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::session {
namespace {

using nanoteleop::testing::g_allocation_count;

constexpr double kServoStiffness = 0.5;  // K_s, N/m: comparable with k_c = 0.2 N/m, so the series is visible

SessionParams ForceDrivenParams() {
  TouchScenarioOptions options;
  options.capillary = false;  // the contact alone: k_e = k_c·k_n/(k_c + k_n) with k_n of the DMT law at the load
  SessionParams params = MakeTouchSessionParams(options);
  params.slave.force_control.enabled = true;
  params.slave.force_control.servo_stiffness = Eigen::Vector3d::Constant(kServoStiffness);
  params.slave.force_control.servo_damping = Eigen::Vector3d::Constant(1e-4);
  return params;
}

struct Press {
  double stage_z = 0.0;  // p_ST.z at rest, m
  double force = 0.0;    // f_T_S.z = k_c·δ, N
  std::uint32_t flags = 0;
};

// Holds the stage reference at (x0, y0, z_ref) for 2 s (the servo settles in (b_s + B_s)/(K_s + k_e) ≈ 15 ms).
Press HoldAt(SlaveSide* slave, teleop::InProcessLink* link, double z_ref, std::uint64_t* sequence) {
  teleop::MasterCommand command;
  command.p_ST_command = {0.0, 0.0, z_ref};
  for (int tick = 0; tick < 2000; ++tick) {
    command.sequence = (*sequence)++;
    link->master_side().SendCommand(command);
    slave->Tick();
  }
  return Press{slave->p_ST().z(), slave->CalcTrueTipForce().z(), slave->last_feedback().status_flags};
}

TEST(ForceDrivenSlaveTest, PressSettlesOnTheServoBalanceAndFeelsTheSeriesStiffness) {
  const SessionParams params = ForceDrivenParams();
  teleop::InProcessLink link({});
  SlaveSide slave(params, &link.slave_side());
  std::uint64_t sequence = 0;
  // Below the surface (z = 0): the stage crosses the jump-in, then presses the lever onto the sample.
  const double z1 = -20e-9, z2 = -24e-9;
  const Press a = HoldAt(&slave, &link, z1, &sequence);
  const Press b = HoldAt(&slave, &link, z2, &sequence);
  ASSERT_TRUE(slave.state().in_contact);
  EXPECT_EQ(a.flags & teleop::kSlaveStageSaturated, 0u);

  // Static balance of step 2b at rest (v = 0): K_s·(p_ref − p) + f_T_S = 0.
  for (const auto& [press, z_ref] : {std::pair{a, z1}, std::pair{b, z2}}) {
    EXPECT_NEAR(press.force, kServoStiffness * (press.stage_z - z_ref), 1e-6 * std::abs(press.force));
  }
  // The press felt through the servo: dF/dz_ref = −K_s·k_e/(K_s + k_e), k_e = k_c·k_n/(k_c + k_n) the lever in series
  // with the DMT contact at the mean load (docs/models.md §9.2). The contact stiffens with the load (k_n ∝ a), so the
  // chord over 4 nm of reference differs from the tangent at the mean load by ~0.1 %; 1 % bounds it.
  const double k_c = params.slave.slave.cantilever.stiffness;
  const auto point = contact::CalcContactAtLoad(params.slave.slave.tip_sample.contact, 0.5 * (a.force + b.force));
  ASSERT_TRUE(point.has_value());
  const double k_e = k_c * point->stiffness / (k_c + point->stiffness);
  const double felt = -(b.force - a.force) / (z2 - z1);
  EXPECT_NEAR(felt, kServoStiffness * k_e / (kServoStiffness + k_e), 0.01 * felt);
  EXPECT_LT(felt, 0.75 * k_e);  // softer than the position-source press (k_e): the servo is in the loop
}

// The stage's disturbance observer (step 2b, Ohnishi, Shibata & Murakami 1996) at f_o = 200 Hz, one sub-step per
// tick: the sampled estimate of the external force follows f̂(k) = (1 − β)·f̂(k − 1) + β·f_T_S(k), β = 1 − e^{−ω_o·h},
// the tip force held over the sub-step — the first-order Q = ω_o/(s + ω_o) on the true tip force (the observer's
// stage model is the plant's). Tolerance: the trapezoidal mean position in the servo's mean force, K_s·h²·|p̈|/12
// per step: large only while the stage leaves rest for the 20 nm step (h = 1 ms is 6 stage time constants; 2.6 % of
// the press force measured in the first ticks, 5 % allowed), below 1e-6 of it once the stage has settled (50 ticks,
// |v| < 1e-12 m/s). At rest the estimate equals the tip force and the stage holds its reference
// exactly against the contact (local force feedback C5 = −1 at DC), where without the observer it yields f_T_S/K_s.
TEST(ForceDrivenSlaveTest, DisturbanceObserverEstimatesTheTipForceAndTheStageHoldsItsReference) {
  SessionParams params = ForceDrivenParams();
  params.slave.force_control.observer_bandwidth_hz = 200.0;
  teleop::InProcessLink link({});
  SlaveSide slave(params, &link.slave_side());
  const double h = 1.0 / params.loop_rate_hz;
  const double beta = 1.0 - std::exp(-2.0 * 3.14159265358979323846 * 200.0 * h);
  teleop::MasterCommand command;
  const double z_ref = -20e-9;
  command.p_ST_command = {0.0, 0.0, z_ref};
  double expected = 0.0, largest = 0.0, worst_transient = 0.0, worst_settled = 0.0;
  for (std::uint64_t tick = 0; tick < 2000; ++tick) {
    command.sequence = tick;
    link.master_side().SendCommand(command);
    const double f_tip = slave.CalcTrueTipForce().z();
    slave.Tick();
    expected += beta * (f_tip - expected);
    largest = std::max(largest, std::abs(f_tip));
    double& worst = tick < 50 ? worst_transient : worst_settled;
    worst = std::max(worst, std::abs(slave.external_force_estimate().z() - expected));
  }
  ASSERT_TRUE(slave.state().in_contact);
  EXPECT_GT(largest, 1e-9);
  EXPECT_LT(worst_transient, 0.05 * largest);
  EXPECT_LT(worst_settled, 1e-6 * largest);
  const double f_rest = slave.CalcTrueTipForce().z();
  EXPECT_NEAR(slave.external_force_estimate().z(), f_rest, 1e-9 * std::abs(f_rest));
  EXPECT_NEAR(slave.p_ST().z(), z_ref, 1e-6 * std::abs(f_rest) / kServoStiffness);
  EXPECT_GT(std::abs(f_rest) / kServoStiffness, 1e-9);  // the offset the observer removes is ≥ 1 nm
}

TEST(ForceDrivenSlaveTest, ActuatorForceBeyondTheLimitIsClampedAndFlagged) {
  SessionParams params = ForceDrivenParams();
  params.slave.force_control.max_force = 1e-9;  // N: far below K_s × 20 nm
  teleop::InProcessLink link({});
  SlaveSide slave(params, &link.slave_side());
  std::uint64_t sequence = 0;
  const double z0 = slave.p_ST().z();
  teleop::MasterCommand command;
  command.p_ST_command = {0.0, 0.0, z0 - 20e-9};
  command.sequence = sequence++;
  link.master_side().SendCommand(command);
  slave.Tick();
  EXPECT_NE(slave.last_feedback().status_flags & teleop::kSlaveStageSaturated, 0u);
  // Open admittance under −1 nN for one tick from rest (the free-space tip force is ~1e-12 N): Δp = −F·(T − τ(1 − e^{−T/τ}))/b_s.
  const double b_s = params.slave.force_control.damping;
  const double tau = 1.0 / (2 * 3.14159265358979323846 * params.slave.force_control.bandwidth_hz);
  const double T = 1.0 / params.loop_rate_hz;
  const double expected = -1e-9 * (T - tau * (1.0 - std::exp(-T / tau))) / b_s;
  EXPECT_NEAR(slave.p_ST().z() - z0, expected, 0.01 * std::abs(expected));
}

TEST(ForceDrivenSlaveTest, PositionPositionTouchRunsWithoutAllocationAndReflectsTheScaledForce) {
  SessionParams params = MakeTouchSessionParams();
  params.controller.kind = teleop::ControllerKind::kPositionPosition;
  teleop::PositionPositionParams& pp = params.controller.position_position;
  const Eigen::Vector3d impedance_scale = params.scaling.scale_factors.ImpedanceScale();
  pp.slave_stiffness = pp.master_stiffness.cwiseQuotient(impedance_scale);  // K_m = α_f·α_p·K_s (controller.h (b))
  pp.slave_damping = pp.master_damping.cwiseQuotient(impedance_scale);
  params.slave.force_control.enabled = true;
  params.slave.force_control.servo_stiffness = pp.slave_stiffness;
  params.slave.force_control.servo_damping = pp.slave_damping;
  SampleRingBuffer ring(20000);
  Session session(params, &ring);
  const long before = g_allocation_count.load();
  session.Run(3000);  // through the jump-in and the press
  EXPECT_EQ(g_allocation_count.load() - before, 0);
  EXPECT_TRUE(session.summary().jump_in_detected);
  EXPECT_EQ(session.summary().slave_failures, 0u);
  // At rest the coupling force is the same spring seen at both scales: f_A_M = K_m·e_m = α_f·K_s·(p_ST − p_ref)
  // = −α_f·F_sa = α_f·f_T_S, the force-reflecting felt force without a force channel.
  const SessionSample& last = ring[ring.size() - 1];
  const double alpha_f = params.scaling.scale_factors.master_newtons_per_tip_newton.z();
  EXPECT_NEAR(last.f_H_M[2], alpha_f * last.f_T_S[2], 0.05 * std::abs(alpha_f * last.f_T_S[2]));
}

TEST(ForceDrivenSlaveTest, TwoPortDampsTheStageWhenNoInputEnergyArrived) {
  // The press of the test above, stepped down 0.2 nm a tick (20 nm in 100 ticks, then held) with commands that
  // carry no master input energy (energy_in_J = 0): every joule the stage puts into the contact is a deficit of the
  // slave port (session/slave_side.h step 2c), so its PC adds damping to F_sa. Without it (observer) the stage does
  // the same press with no correction. The added damping is at most (b_s + B_s)/2, so it slows the press but
  // cannot stop it: a deficit remains, and the PC keeps dissipating while the stage moves (measured: 0.08 mJ
  // dissipated, 1.66 mJ of deficit left; the stage 0.094 nm higher at the end of the ramp).
  const auto press = [](teleop::PassivityMethod method) {
    SessionParams params = ForceDrivenParams();
    params.passivity_method = method;
    teleop::InProcessLink link({});
    SlaveSide slave(params, &link.slave_side());
    teleop::MasterCommand command;
    double deepest = 0.0;
    for (std::uint64_t tick = 0; tick < 400; ++tick) {
      command.sequence = tick;
      command.p_ST_command = {0.0, 0.0, -0.2e-9 * static_cast<double>(std::min<std::uint64_t>(tick, 100))};
      link.master_side().SendCommand(command);
      slave.Tick();
      if (tick == 100) deepest = slave.p_ST().z();
    }
    return std::pair{deepest, slave.two_port_state()};
  };
  const auto [free_z, free_state] = press(teleop::PassivityMethod::kObserver);
  const auto [damped_z, damped_state] = press(teleop::PassivityMethod::kTwoPort);
  EXPECT_EQ(free_state.dissipated_J.z(), 0.0);
  EXPECT_GT(damped_state.dissipated_J.z(), 0.0);
  EXPECT_GT(damped_state.output_J.z(), 0.0);  // the limited damping leaves a deficit
  EXPECT_GT(damped_z, free_z);                 // the damped stage lags the command more at the end of the ramp
}

}  // namespace
}  // namespace nanoteleop::session
