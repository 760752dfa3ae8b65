// teleop/two_port_passivity.h: the port energies and both passivity controllers against hand-computed ticks, the
// sequence rule of the received energies (newer only; lost or late = zero energy added) and saturation.
#include "teleop/two_port_passivity.h"

#include <gtest/gtest.h>

#include <limits>

#include "common/error.h"

namespace nanoteleop::teleop {
namespace {

// α_p = 1e-6, α_f = 1e8 on every axis: α_f/α_p = 1e14, α_f·α_p = 100; ΔT = 1 ms.
TwoPortPassivityParams Params() {
  TwoPortPassivityParams p;
  p.scales.slave_meters_per_master_meter = Eigen::Vector3d::Constant(1e-6);
  p.scales.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(1e8);
  p.sample_period_s = 1e-3;
  p.max_damping = Eigen::Vector3d::Constant(50.0);
  p.min_velocity = 1e-6;
  return p;
}

// Every hand value below is a product of a few exact decimal factors: a few ulps.
constexpr double kTol = 1e-15;

TEST(TwoPortPassivity, MasterInputIsBookedAndSent) {
  const TwoPortPassivityController pc(Params());
  TwoPortState state;
  // Pressing down (v = −0.1 m/s) against a reflected push-back f_A = +2 N: P_M = −f_A·v = 0.2 W in, 0.2 mJ a tick.
  const TwoPortMasterOutput out = pc.UpdateMaster(Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(0, 0, -0.1), &state);
  EXPECT_EQ(out.status, PassivityStatus::kPassive);
  EXPECT_EQ(out.f_A_M.z(), 2.0);
  EXPECT_NEAR(state.input_J.z(), 2e-4, kTol);
  EXPECT_EQ(state.output_J.z(), 0.0);
}

TEST(TwoPortPassivity, MasterOutputUpToTheReceivedInputThenDamping) {
  const TwoPortPassivityController pc(Params());
  TwoPortState state;
  ASSERT_TRUE(TakePeerEnergy(1, Eigen::Vector3d(0, 0, 3e-4), &state));  // the slave has taken in 0.3 mJ
  // Rebound: v = +0.1 m/s with f_A = +2 N puts out 0.2 mJ a tick. First tick: 0.2 ≤ 0.3 mJ, untouched.
  TwoPortMasterOutput out = pc.UpdateMaster(Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(0, 0, 0.1), &state);
  EXPECT_EQ(out.status, PassivityStatus::kPassive);
  EXPECT_EQ(out.f_A_M.z(), 2.0);
  EXPECT_NEAR(state.output_J.z(), 2e-4, kTol);
  // Second tick: E_out = 0.4 mJ, deficit W = 0.1 mJ, α = W/(ΔT·v²) = 1e-4/(1e-3·0.01) = 10 N·s/m,
  // f_A' = 2 − 10·0.1 = 1 N; E_PC = ΔT·α·v² = 0.1 mJ, so E_out = 0.3 mJ = E_in,S again.
  out = pc.UpdateMaster(Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(0, 0, 0.1), &state);
  EXPECT_EQ(out.status, PassivityStatus::kDissipating);
  EXPECT_NEAR(state.correction.z(), 10.0, 1e-12);
  EXPECT_NEAR(out.f_A_M.z(), 1.0, 1e-13);
  EXPECT_NEAR(state.dissipated_J.z(), 1e-4, kTol);
  EXPECT_NEAR(state.output_J.z(), 3e-4, kTol);
}

TEST(TwoPortPassivity, MasterDampingSaturatesAndKeepsTheDeficit) {
  TwoPortPassivityParams p = Params();
  p.max_damping = Eigen::Vector3d::Constant(4.0);
  const TwoPortPassivityController pc(p);
  TwoPortState state;  // nothing received: every output is a deficit
  // 0.2 mJ out needs α = 2e-4/(1e-3·0.01) = 20 N·s/m; the limit 4 dissipates 4e-5 J, 1.6e-4 J stays.
  const TwoPortMasterOutput out = pc.UpdateMaster(Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(0, 0, 0.1), &state);
  EXPECT_EQ(out.status, PassivityStatus::kSaturated);
  EXPECT_NEAR(out.f_A_M.z(), 2.0 - 0.4, 1e-13);
  EXPECT_NEAR(state.output_J.z(), 1.6e-4, kTol);
  // Below v_min nothing can be dissipated: the deficit waits.
  const TwoPortMasterOutput slow = pc.UpdateMaster(Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(0, 0, 5e-7), &state);
  EXPECT_EQ(slow.status, PassivityStatus::kSaturated);
  EXPECT_EQ(slow.f_A_M.z(), 2.0);
  EXPECT_NEAR(state.output_J.z(), 1.6e-4 + 1e-3 * 2.0 * 5e-7, kTol);
}

TEST(TwoPortPassivity, OnlyANewerSequenceIsTakenSoLostOrLateSamplesAddNothing) {
  TwoPortState state;
  EXPECT_TRUE(TakePeerEnergy(5, Eigen::Vector3d(1, 2, 3), &state));
  EXPECT_FALSE(TakePeerEnergy(4, Eigen::Vector3d(9, 9, 9), &state));  // late (reordered): ignored
  EXPECT_FALSE(TakePeerEnergy(5, Eigen::Vector3d(9, 9, 9), &state));  // duplicate: ignored
  EXPECT_EQ(state.peer_input_J, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(TakePeerEnergy(6, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), &state));
  EXPECT_EQ(state.peer_sequence, 5u);
  // 6, 7 lost: the last value stays (no extrapolation); 8 carries everything up to it.
  EXPECT_TRUE(TakePeerEnergy(8, Eigen::Vector3d(4, 5, 6), &state));
  EXPECT_EQ(state.peer_input_J, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(state.peer_sequence, 8u);
}

TEST(TwoPortPassivity, SlaveMotionIsSlowedToTheReceivedInput) {
  const TwoPortPassivityController pc(Params());
  TwoPortState state;
  ASSERT_TRUE(TakePeerEnergy(0, Eigen::Vector3d(0, 0, 1e-4), &state));  // the master has put in 0.1 mJ
  // Stage commanded down at 0.1 um/s (master scale v = −0.1 m/s) against a repulsive 20 nN (F = α_f·F_e = −2 N):
  // P_S = F·v = 0.2 W out, 0.2 mJ this tick, 0.1 mJ over the received input.
  // β = W/(ΔT·F²) = 1e-4/(1e-3·4) = 0.025 m/(N·s), v' = −0.1 − 0.025·(−2) = −0.05 m/s → v_ST' = −0.05 um/s.
  const TwoPortSlaveMotionOutput out =
      pc.UpdateSlaveMotion(Eigen::Vector3d(0, 0, -1e-7), Eigen::Vector3d(0, 0, 2e-8), &state);
  EXPECT_EQ(out.status, PassivityStatus::kDissipating);
  EXPECT_NEAR(state.correction.z(), 0.025, 1e-15);
  EXPECT_NEAR(out.v_ST.z(), -5e-8, 1e-20);
  EXPECT_NEAR(state.output_J.z(), 1e-4, kTol);
  EXPECT_NEAR(state.dissipated_J.z(), 1e-4, kTol);
  // Nothing more received: the next output tick is halted (v' = 0, β = v/F), the deficit is exactly its output.
  const TwoPortSlaveMotionOutput halted =
      pc.UpdateSlaveMotion(Eigen::Vector3d(0, 0, -1e-7), Eigen::Vector3d(0, 0, 2e-8), &state);
  EXPECT_NEAR(halted.v_ST.z(), 0.0, 1e-22);
  EXPECT_NEAR(state.output_J.z(), 1e-4, kTol);
  // Motion away from the surface (the environment pushes energy in): passed through, booked as input 0.2 mJ.
  const TwoPortSlaveMotionOutput back =
      pc.UpdateSlaveMotion(Eigen::Vector3d(0, 0, 1e-7), Eigen::Vector3d(0, 0, 2e-8), &state);
  EXPECT_EQ(back.status, PassivityStatus::kPassive);
  EXPECT_EQ(back.v_ST.z(), 1e-7);
  EXPECT_NEAR(state.input_J.z(), 2e-4, kTol);
}

TEST(TwoPortPassivity, SlaveMotionSaturatesWhenAnOldDeficitExceedsThisTick) {
  const TwoPortPassivityController pc(Params());
  TwoPortState state;
  state.output_J.z() = 5e-4;  // an earlier deficit
  const TwoPortSlaveMotionOutput out =
      pc.UpdateSlaveMotion(Eigen::Vector3d(0, 0, -1e-7), Eigen::Vector3d(0, 0, 2e-8), &state);
  EXPECT_EQ(out.status, PassivityStatus::kSaturated);
  EXPECT_NEAR(out.v_ST.z(), 0.0, 1e-22);  // at most halted, never reversed
  EXPECT_NEAR(state.output_J.z(), 5e-4, kTol);
}

TEST(TwoPortPassivity, ForceDrivenSlaveGetsDampingWithinItsLimits) {
  const TwoPortPassivityController pc(Params());
  TwoPortState state;
  // Stage moving down at 0.1 um/s against 20 nN: 0.2 mJ out, nothing received. β = 2e-4/(1e-3·0.01) = 20 N·s/m at
  // master scale = 0.2 N·s/m at the slave (÷ α_f·α_p = 100): F_damp = −0.2·(−1e-7) = +2e-8 N.
  TwoPortSlaveForceOutput out = pc.UpdateSlaveForce(Eigen::Vector3d(0, 0, -1e-7), Eigen::Vector3d(0, 0, 2e-8),
                                                    Eigen::Vector3d::Constant(1.0), &state);
  EXPECT_EQ(out.status, PassivityStatus::kDissipating);
  EXPECT_NEAR(out.f_damping_S.z(), 2e-8, 1e-22);
  EXPECT_NEAR(state.output_J.z(), 0.0, kTol);
  EXPECT_NEAR(state.dissipated_J.z(), 2e-4, kTol);
  // The caller's limit 0.05 N·s/m (slave) = 5 N·s/m (master): a quarter is dissipated, the rest waits.
  out = pc.UpdateSlaveForce(Eigen::Vector3d(0, 0, -1e-7), Eigen::Vector3d(0, 0, 2e-8), Eigen::Vector3d::Constant(0.05),
                            &state);
  EXPECT_EQ(out.status, PassivityStatus::kSaturated);
  EXPECT_NEAR(out.f_damping_S.z(), 5e-9, 1e-22);
  EXPECT_NEAR(state.output_J.z(), 1.5e-4, kTol);
}

TEST(TwoPortPassivity, InvalidInputChangesNothing) {
  const TwoPortPassivityController pc(Params());
  TwoPortState state;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TwoPortMasterOutput out = pc.UpdateMaster(Eigen::Vector3d(nan, 0, 1), Eigen::Vector3d(0, 0, 1), &state);
  EXPECT_EQ(out.status, PassivityStatus::kInvalidInput);
  EXPECT_EQ(out.f_A_M.z(), 1.0);
  EXPECT_EQ(state.input_J, Eigen::Vector3d::Zero());
  EXPECT_EQ(state.output_J, Eigen::Vector3d::Zero());
}

TEST(TwoPortPassivity, ParamsAreValidated) {
  TwoPortPassivityParams p = Params();
  p.max_damping.y() = 0.0;
  EXPECT_THROW(TwoPortPassivityController{p}, common::ValidationError);
  p = Params();
  p.min_velocity = -1.0;
  EXPECT_THROW(TwoPortPassivityController{p}, common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
