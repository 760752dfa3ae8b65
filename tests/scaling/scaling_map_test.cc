#include "scaling/scaling_map.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/validation.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::scaling {
namespace {

ScalingMapParams Esrf() {
  ScalingMapParams p;
  p.scale_factors.slave_meters_per_master_meter.setConstant(1e-6);
  p.scale_factors.master_newtons_per_tip_newton.setConstant(1e8);
  return p;
}

TEST(ScalingMapTest, EsrfPositionAndForceMapping) {
  const ScalingMap map(Esrf());
  ScalingMapState state = map.MakeAnchoredState(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  PositionCommand cmd;
  EXPECT_EQ(map.MapPosition(Eigen::Vector3d(0, 0, 1e-3), Eigen::Vector3d(0, 0, 1e-2), true, &state, &cmd),
            ScalingStatus::kOk);
  // V16: 1 mm → 1 nm; 10 mm/s → 10 nm/s. Products of decimal powers: a few ulps.
  EXPECT_NEAR(cmd.p_ST.z(), 1e-9, 1e-24);
  EXPECT_NEAR(cmd.v_ST.z(), 1e-8, 1e-23);
  ForceCommand force;
  EXPECT_EQ(map.MapForce(Eigen::Vector3d(0, 0, -1e-9), &force), ScalingStatus::kOk);
  EXPECT_NEAR(force.f_H_M.z(), -0.1, 1e-16);  // adhesion pulls the hand toward the sample
  EXPECT_NEAR(map.ImpedanceScale().z(), 100.0, 1e-12);
  EXPECT_NEAR(map.PowerScale().z(), 1e14, 1e-2);
}

TEST(ScalingMapTest, PositionRoundTripIsIdentity) {
  const ScalingMap map(ScalingMapParams{});  // §12: 1e-5 xy, 1e-6 z
  const ScalingMapState state =
      map.MakeAnchoredState(Eigen::Vector3d(0.01, -0.02, 0.005), Eigen::Vector3d(1e-6, 2e-6, -1e-7));
  for (double x = -0.07; x <= 0.07; x += 0.01) {
    for (double z = -0.03; z <= 0.03; z += 0.005) {
      const Eigen::Vector3d p_MH(x, 0.5 * x, z);
      ScalingMapState s = state;
      PositionCommand cmd;
      ASSERT_NE(map.MapPosition(p_MH, Eigen::Vector3d::Zero(), true, &s, &cmd), ScalingStatus::kNonFiniteInput);
      const Eigen::Vector3d back = map.CalcMasterPosition(s, cmd.p_ST);
      // (o + αp) − o then ÷ α: cancellation of |o| ≲ 1e-6 m against αp ≲ 1e-6 m → ~1e-16 relative of |o|/α ≈ 0.1 m.
      EXPECT_NEAR((back - p_MH).norm(), 0.0, 1e-15) << x << " " << z;
    }
  }
}

TEST(ScalingMapTest, ClutchHoldsThenReanchorsWithoutJump) {
  const ScalingMap map(Esrf());
  ScalingMapState state = map.MakeAnchoredState(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  PositionCommand cmd;
  const Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  map.MapPosition(Eigen::Vector3d(0, 0, 0.02), v0, true, &state, &cmd);  // tip at 20 nm
  const Eigen::Vector3d held = cmd.p_ST;
  // Disengage and move the master back to 0: the slave holds.
  EXPECT_EQ(map.MapPosition(Eigen::Vector3d(0, 0, 0.01), Eigen::Vector3d(0, 0, -1), false, &state, &cmd),
            ScalingStatus::kHolding);
  EXPECT_EQ(cmd.p_ST, held);
  EXPECT_EQ(cmd.v_ST, Eigen::Vector3d::Zero());
  map.MapPosition(Eigen::Vector3d(0, 0, 0.0), v0, false, &state, &cmd);
  EXPECT_EQ(cmd.p_ST, held);
  // Re-engage at 0: the command continues from `held` (to rounding of (held − α·0) + α·0: exact here).
  EXPECT_EQ(map.MapPosition(Eigen::Vector3d(0, 0, 0.0), v0, true, &state, &cmd), ScalingStatus::kOk);
  EXPECT_NEAR((cmd.p_ST - held).norm(), 0.0, 1e-24);
  // Further motion adds α_p·Δ: 15 mm more → 35 nm in total.
  map.MapPosition(Eigen::Vector3d(0, 0, 0.015), v0, true, &state, &cmd);
  EXPECT_NEAR(cmd.p_ST.z(), 35e-9, 1e-23);
}

TEST(ScalingMapTest, ReanchorAtArbitraryPositionHasNoJump) {
  const ScalingMap map(ScalingMapParams{});
  ScalingMapState state = map.MakeAnchoredState(Eigen::Vector3d(0.0123, 0.0456, -0.0078),
                                                Eigen::Vector3d(3.3e-6, -7.7e-6, 1.1e-6));
  PositionCommand cmd;
  map.MapPosition(Eigen::Vector3d(0.031, -0.017, 0.022), Eigen::Vector3d::Zero(), true, &state, &cmd);
  const Eigen::Vector3d held = cmd.p_ST;
  map.MapPosition(Eigen::Vector3d(-0.05, 0.04, -0.02), Eigen::Vector3d::Zero(), false, &state, &cmd);
  map.MapPosition(Eigen::Vector3d(-0.0512, 0.0399, -0.0211), Eigen::Vector3d::Zero(), true, &state, &cmd);
  // (p − αq) + αq: two roundings of ~1e-5 m quantities: ≤ 2 ulps ≈ 4e-21 m.
  EXPECT_NEAR((cmd.p_ST - held).cwiseAbs().maxCoeff(), 0.0, 1e-20);
}

TEST(ScalingMapTest, WorkspaceLimitsClampBothSides) {
  ScalingMapParams params = Esrf();
  params.slave_workspace = WorkspaceBox::Centered(Eigen::Vector3d(1e-6, 1e-6, 10e-9));
  const ScalingMap map(params);
  ScalingMapState state = map.MakeAnchoredState(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  PositionCommand cmd;
  // Master beyond its z limit (35 mm): clamped to 35 mm → 35 nm → slave clamped to 10 nm.
  EXPECT_EQ(map.MapPosition(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0, 0, 1), true, &state, &cmd),
            ScalingStatus::kClamped);
  EXPECT_EQ(cmd.master_clamped_axes, kAxisZ);
  EXPECT_EQ(cmd.slave_clamped_axes, kAxisZ);
  EXPECT_EQ(cmd.p_ST.z(), 10e-9);
  EXPECT_EQ(cmd.v_ST.z(), 0.0);
  // Slave clamp only: 20 mm → 20 nm > 10 nm.
  map.MapPosition(Eigen::Vector3d(0, 0, 0.02), Eigen::Vector3d::Zero(), true, &state, &cmd);
  EXPECT_EQ(cmd.master_clamped_axes, 0);
  EXPECT_EQ(cmd.slave_clamped_axes, kAxisZ);
  // Back inside: no offset drift from clamping.
  map.MapPosition(Eigen::Vector3d(0, 0, 0.005), Eigen::Vector3d::Zero(), true, &state, &cmd);
  EXPECT_NEAR(cmd.p_ST.z(), 5e-9, 1e-24);
}

TEST(ScalingMapTest, ForceSaturationAndCompressionRoundTrip) {
  ScalingMapParams params = Esrf();
  ScalingMap saturating(params);
  ForceCommand out;
  // 25 nN pull-off → 2.5 N (docs/models.md §9.5 step 5), inside the 3 N limit.
  EXPECT_EQ(saturating.MapForce(Eigen::Vector3d(0, 0, -25e-9), &out), ScalingStatus::kOk);
  EXPECT_NEAR(out.f_H_M.z(), -2.5, 1e-15);
  EXPECT_EQ(saturating.MapForce(Eigen::Vector3d(0, 0, -50e-9), &out), ScalingStatus::kClamped);
  EXPECT_NEAR(out.f_H_M.z(), -3.0, 1e-15);
  EXPECT_EQ(out.saturated_axes, kAxisZ);

  params.force_shaping.compression = ForceCompression::kLogarithmic;
  params.force_shaping.saturation = ForceSaturation::kNone;
  const ScalingMap compressing(params);
  const Eigen::Vector3d f_T_S(2e-9, -1e-9, -40e-9);
  compressing.MapForce(f_T_S, &out);
  EXPECT_TRUE(out.compressed);
  EXPECT_LT(out.f_H_M.norm(), 1e8 * f_T_S.norm());
  // exp/log pair: relative error ≲ 10 ulps × |F|/F_s ≈ 1e-14.
  EXPECT_NEAR((compressing.CalcTipForce(out.f_H_M) - f_T_S).norm(), 0.0, 1e-14 * f_T_S.norm());
}

TEST(ScalingMapTest, NonFiniteInputLeavesStateUntouched) {
  const ScalingMap map(Esrf());
  ScalingMapState state = map.MakeAnchoredState(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1e-9));
  PositionCommand cmd;
  cmd.p_ST.setConstant(7.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(map.MapPosition(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero(), true, &state, &cmd),
            ScalingStatus::kNonFiniteInput);
  EXPECT_EQ(cmd.p_ST, Eigen::Vector3d::Constant(7.0));
  EXPECT_EQ(state.last_p_ST, Eigen::Vector3d(0, 0, 1e-9));
  ForceCommand force;
  EXPECT_EQ(map.MapForce(Eigen::Vector3d(0, 0, nan), &force), ScalingStatus::kNonFiniteInput);
}

TEST(ScalingMapTest, PerTickMapsDoNotAllocate) {
  const ScalingMap map(Esrf());
  ScalingMapState state = map.MakeAnchoredState(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  PositionCommand cmd;
  ForceCommand force;
  const long before = testing::g_allocation_count.load();
  for (int k = 0; k < 1000; ++k) {
    const double x = 1e-5 * k;
    map.MapPosition(Eigen::Vector3d(x, -x, x), Eigen::Vector3d::Zero(), (k / 100) % 2 == 0, &state, &cmd);
    map.MapForce(Eigen::Vector3d(0, 0, -1e-11 * k), &force);
  }
  EXPECT_EQ(testing::g_allocation_count.load(), before);
}

TEST(ScalingMapTest, ValidationRejectsBadWorkspace) {
  ScalingMapParams params;
  params.slave_workspace.lower.z() = 1.0;
  EXPECT_THROW(ScalingMap{params}, common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::scaling

namespace nanoteleop::scaling {
namespace {

TEST(ScalingMapTest, AllocationCounterSeesAnAllocation) {
  const long before = testing::g_allocation_count.load();
  auto* p = new double(1.0);
  EXPECT_EQ(testing::g_allocation_count.load(), before + 1);
  delete p;
}

}  // namespace
}  // namespace nanoteleop::scaling
