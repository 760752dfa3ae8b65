#include "teleop/passivity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/validation.h"
#include "teleop/controller.h"
#include "teleop/transport.h"

namespace nanoteleop::teleop {
namespace {

scaling::ScaleFactors Esrf() {
  scaling::ScaleFactors s;
  s.slave_meters_per_master_meter = Eigen::Vector3d(1e-5, 1e-5, 1e-6);
  s.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(1e8);
  return s;
}

TEST(ScaledPassivityObserver, IdealScaledTeleoperatorStoresNoEnergy) {
  PassivityParams p;
  p.scales = Esrf();
  p.controller_enabled = false;
  const ScaledPassivityController po(p);
  PassivityState state;
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Vector3d v_m = Eigen::Vector3d::Constant(0.01 * std::sin(0.01 * n));
    const Eigen::Vector3d f_tip = Eigen::Vector3d::Constant(1e-9 * std::cos(0.013 * n));
    const Eigen::Vector3d f_a = p.scales.master_newtons_per_tip_newton.cwiseProduct(f_tip);  // f_A = α_f∘f_T_S
    const Eigen::Vector3d v_s = p.scales.slave_meters_per_master_meter.cwiseProduct(v_m);    // v_s = α_p∘v_m
    po.Update(f_a, v_m, f_tip, v_s, &state);
  }
  // Each tick cancels to round-off: |terms| ≈ 1e-3·0.1 W·1e-3 s = 1e-7 J, 1000 ticks, relative 1e-16.
  EXPECT_LT(state.energy_J.cwiseAbs().maxCoeff(), 1e-18);
}

TEST(ScaledPassivityObserver, UnweightedPowerWouldNotBePassive) {
  // The same tick with the tip power counted without α_f/α_p: the observer must use the weight (docs/models.md §9.4).
  PassivityParams p;
  p.scales = Esrf();
  p.controller_enabled = false;
  const ScaledPassivityController po(p);
  PassivityState state;
  // Tip pushed into a repulsive surface at 1 nm/s with 1 nN: the environment absorbs 1e-18 W → scaled 1e-4 W.
  po.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1e-9), Eigen::Vector3d(0, 0, -1e-9),
            &state);
  EXPECT_NEAR(state.energy_J.z(), -1e-3 * 1e14 * 1e-18, 1e-22);  // ΔT·(α_f/α_p)·f_T_S·v_ST
}

struct RunResult {
  double max_abs_x_last = 0.0;   ///< m, last second
  double max_abs_x_first = 0.0;  ///< m, first second
  double min_energy = 0.0;       ///< J
  double dissipated = 0.0;       ///< J
  bool finite = true;
};

/// Hard contact through a delayed link: 1-DOF master (m = 0.2 kg, device damping 0.2 N·s/m) held by a hand
/// (k_h = 300 N/m, b_h = 1 N·s/m) that pushes toward −2 mm; force-reflecting servo (b_v = 0); ideal position-source
/// slave on a bilateral linear contact k_e = 10 N/m at the tip (felt K = α_f·α_p·k_e = 1000 N/m); 1 tick of delay
/// each way at 1 kHz (plus the ZOH and the loop ordering: ≈ 3.5 ms lag). Coupled bound (§9.4) with b = 1.2 N·s/m:
/// ≈ b/τ ≈ 340 N/m < 1000 N/m → unstable without the PC.
RunResult RunHardContact(bool pc_enabled, bool observe, int delay = 1, double k_e = 10.0, double b = 1.2) {
  const double t_period = 1e-3, m = 0.2, k_h = 300.0, x_hand = -2e-3;
  ForceReflectingParams fp;
  fp.common.scales = Esrf();
  fp.virtual_damping.setZero();
  const ForceReflectingServo controller(fp);
  ForceReflectingServo::State controller_state;
  PassivityParams pp;
  pp.scales = Esrf();
  pp.sample_period_s = t_period;
  pp.controller_enabled = pc_enabled;
  pp.max_damping = Eigen::Vector3d::Constant(300.0);  // below the ZOH damping limit 2m/T = 400 N·s/m
  const ScaledPassivityController pc(pp);
  PassivityState pc_state;
  InProcessLink link(InProcessLinkParams{ChannelParams{delay, 0.0, 1}, ChannelParams{delay, 0.0, 2}});

  double x = 0.0, v = 0.0;
  MasterCommand received_command;
  SlaveFeedback feedback;
  RunResult result;
  const int ticks = 6000;
  for (int n = 0; n < ticks; ++n) {
    const double t = n * t_period;
    // Slave: ideal position source at the (delayed) reference; bilateral linear contact at the tip.
    link.slave_side().ReceiveLatestCommand(&received_command);
    SlaveFeedback out;
    out.sequence = static_cast<std::uint64_t>(n);
    out.timestamp_s = t;
    out.p_ST = received_command.p_ST_command;
    out.v_ST = received_command.v_ST_command;
    out.f_T_S = ToWire(-k_e * AsEigen(received_command.p_ST_command));
    link.slave_side().SendFeedback(out);
    // Master.
    link.master_side().ReceiveLatestFeedback(&feedback);
    MasterMeasurement meas;
    meas.timestamp_s = t;
    meas.p_MH = Eigen::Vector3d(0, 0, x);
    meas.v_MH = Eigen::Vector3d(0, 0, v);
    const ControllerOutput co = controller.Update(meas, feedback, t_period, &controller_state);
    double f_a = co.f_A_M.z();
    if (observe) {
      f_a = pc.Update(co.f_A_M, meas.v_MH, AsEigen(feedback.f_T_S), AsEigen(feedback.v_ST), &pc_state).f_A_M.z();
    }
    link.master_side().SendCommand(MakeMasterCommand(static_cast<std::uint64_t>(n), meas, co));
    // Plant over one tick with the force held (ZOH): RK4, 10 substeps.
    const auto acc = [&](double xx, double vv) { return (f_a - b * vv - k_h * (xx - x_hand)) / m; };
    const double h = t_period / 10.0;
    for (int k = 0; k < 10; ++k) {
      const double k1x = v, k1v = acc(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
      x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    if (!std::isfinite(x) || std::abs(x) > 1.0) {  // diverged beyond any workspace: stop
      result.finite = false;
      result.max_abs_x_last = std::numeric_limits<double>::infinity();
      break;
    }
    if (n < 1000) result.max_abs_x_first = std::max(result.max_abs_x_first, std::abs(x));
    if (n >= ticks - 1000) result.max_abs_x_last = std::max(result.max_abs_x_last, std::abs(x));
  }
  result.min_energy = pc_state.min_energy_J.z();
  result.dissipated = pc_state.dissipated_J.z();
  return result;
}

TEST(ScaledPassivityController, KeepsHardDelayedContactStableWhereTheBareLoopDiverges) {
  const RunResult bare = RunHardContact(/*pc_enabled=*/false, /*observe=*/true);  // observer only
  const RunResult with_pc = RunHardContact(/*pc_enabled=*/true, /*observe=*/true);
  std::printf("hard contact: bare max|x| last s = %g m (finite %d), observer min E = %g J; "
              "with PC max|x| last s = %g m, min E = %g J, dissipated = %g J\n",
              bare.max_abs_x_last, bare.finite, bare.min_energy, with_pc.max_abs_x_last, with_pc.min_energy,
              with_pc.dissipated);
  // Without PC: diverges (grows past 10× the 2 mm hand excursion or leaves the workspace) and the observer sees
  // the generated energy (E_obs < 0).
  EXPECT_TRUE(!bare.finite || bare.max_abs_x_last > 10 * 2e-3);
  EXPECT_LT(bare.min_energy, -1e-3);
  // With PC: bounded within the hand excursion, and E_obs ≥ −ε. The only negative residue left is from ticks where
  // α hits the 300 N·s/m limit or |v| ≤ v_min (measured −4.5e-5 J); ε = 1e-4 J is 1/6 of the hand-spring energy
  // ½·k_h·(2 mm)² = 6e-4 J and seven orders below the deficit of the bare run.
  EXPECT_TRUE(with_pc.finite);
  EXPECT_LT(with_pc.max_abs_x_last, 2e-3);
  EXPECT_GE(with_pc.min_energy, -1e-4);
  EXPECT_GT(with_pc.dissipated, 0.0);
}

TEST(ScaledPassivityController, DampingLimitAndValidation) {
  PassivityParams p;
  p.max_damping = Eigen::Vector3d::Constant(1.0);
  const ScaledPassivityController pc(p);
  PassivityState s;
  // Master pushes energy out: f_A = +1 N along v = +1 m/s for 1 ms → E = −1e-3 J; α needed = 1 N·s/m, limit 1.
  auto out = pc.Update(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(),
                       Eigen::Vector3d::Zero(), &s);
  EXPECT_EQ(out.status, PassivityStatus::kDissipating);
  EXPECT_NEAR(out.f_A_M.x(), 0.0, 1e-15);  // F − α·v = 1 − 1·1
  EXPECT_NEAR(s.energy_J.x(), 0.0, 1e-18);
  out = pc.Update(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), &s);
  EXPECT_EQ(out.status, PassivityStatus::kSaturated);  // needs α = 3, limited to 1
  EXPECT_NEAR(s.energy_J.x(), -2e-3, 1e-15);
  p.max_damping.y() = 0.0;
  EXPECT_THROW(ScaledPassivityController{p}, common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
