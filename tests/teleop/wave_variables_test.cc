// teleop/wave_variables.h: the wave transform against its closed forms — each port's power is (u² − w²)/2, an
// undelayed channel is transparent, a zero wave carries no energy — and the passivity of the master's wave filter.
#include "teleop/wave_variables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/random.h"

namespace nanoteleop::teleop {
namespace {

WaveVariableParams Params() {
  WaveVariableParams p;
  p.scales.slave_meters_per_master_meter = Eigen::Vector3d(1e-5, 1e-5, 1e-6);
  p.scales.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(1e8);
  p.impedance = 0.8;
  return p;
}

// Sums and products of a few O(1) values: a few ulps.
constexpr double kTol = 1e-14;

TEST(WaveVariables, EachPortExchangesHalfTheDifferenceOfTheSquaredWaves) {
  const WaveVariableParams p = Params();
  const Eigen::Vector3d v_m(0.03, -0.1, 0.2);
  const Eigen::Vector3d w_m(0.4, 0.1, -0.3);
  const MasterWaveOutput master = CalcMasterWave(p, v_m, w_m);
  // Master: F_m = −f_A_M goes into the network at v_m.
  const Eigen::Vector3d power_master = (-master.f_A_M).cwiseProduct(v_m);
  const Eigen::Vector3d waves_master = 0.5 * (master.u.cwiseAbs2() - w_m.cwiseAbs2());
  EXPECT_LT((power_master - waves_master).cwiseAbs().maxCoeff(), kTol);
  // Slave: F_s = −α_f·f_T_S comes out of the network at ẋ_s = v_ST/α_p.
  const Eigen::Vector3d u_s(0.2, -0.5, 0.1);
  const Eigen::Vector3d f_T_S(1e-9, -2e-9, 3e-9);
  const SlaveWaveOutput slave = CalcSlaveWave(p, u_s, f_T_S);
  const Eigen::Vector3d force = -p.scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S);
  const Eigen::Vector3d velocity = slave.v_ST_command.cwiseQuotient(p.scales.slave_meters_per_master_meter);
  const Eigen::Vector3d power_slave = force.cwiseProduct(velocity);
  const Eigen::Vector3d waves_slave = 0.5 * (u_s.cwiseAbs2() - slave.w.cwiseAbs2());
  EXPECT_LT((power_slave - waves_slave).cwiseAbs().maxCoeff(), kTol);
}

TEST(WaveVariables, AnUndelayedChannelIsTransparent) {
  // Master and slave solved together without delay: u_s = u_m and w_m = w_s give F_m = F_s and ẋ_s = v_m. With
  // u_m = √(2b)·v_m − w_m and w_s = u_m − √(2/b)·F_s, the consistent w is (√(2b)·v_m − √(2/b)·F_s)/2.
  const WaveVariableParams p = Params();
  const double b = p.impedance;
  const Eigen::Vector3d v_m(0.01, 0.02, -0.05);
  const Eigen::Vector3d f_T_S(0.0, 1e-9, 2e-9);
  const Eigen::Vector3d force = -p.scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S);
  const Eigen::Vector3d w = 0.5 * (std::sqrt(2 * b) * v_m - std::sqrt(2 / b) * force);
  const MasterWaveOutput master = CalcMasterWave(p, v_m, w);
  const SlaveWaveOutput slave = CalcSlaveWave(p, master.u, f_T_S);
  EXPECT_LT((slave.w - w).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((-master.f_A_M - force).cwiseAbs().maxCoeff(), 1e-13);  // F_m = F_s
  const Eigen::Vector3d velocity = slave.v_ST_command.cwiseQuotient(p.scales.slave_meters_per_master_meter);
  EXPECT_LT((velocity - v_m).cwiseAbs().maxCoeff(), kTol);
}

TEST(WaveVariables, AZeroWaveCarriesNoEnergy) {
  // A missing sample is a zero wave: the master then only damps (F_m·v_m = b·v_m² ≥ 0) and the slave only yields
  // to its force (F_s·ẋ_s = −F_s²/b ≤ 0): neither port can take energy out of the channel.
  const WaveVariableParams p = Params();
  const Eigen::Vector3d v_m(0.1, -0.2, 0.3);
  const MasterWaveOutput master = CalcMasterWave(p, v_m, Eigen::Vector3d::Zero());
  EXPECT_LT((-master.f_A_M - p.impedance * v_m).cwiseAbs().maxCoeff(), kTol);
  const Eigen::Vector3d f_T_S(1e-9, -1e-9, 2e-9);
  const SlaveWaveOutput slave = CalcSlaveWave(p, Eigen::Vector3d::Zero(), f_T_S);
  const Eigen::Vector3d force = -p.scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S);
  const Eigen::Vector3d velocity = slave.v_ST_command.cwiseQuotient(p.scales.slave_meters_per_master_meter);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(force[i] * velocity[i], -force[i] * force[i] / p.impedance, kTol);
  }
}

TEST(WaveVariables, TheMastersWaveFilterNeverPutsOutMoreEnergyThanItReceived) {
  // Σ_{k≤n} ŵ(k)² ≤ Σ_{k≤n} w(k)² for every n, on a seeded random wave with zeros (lost samples), and the Nyquist
  // echo (+1, −1, …) is removed after its first sample.
  common::RandomGenerator random(42);
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  Eigen::Vector3d energy_in = Eigen::Vector3d::Zero();
  Eigen::Vector3d energy_out = Eigen::Vector3d::Zero();
  for (int n = 0; n < 10000; ++n) {
    Eigen::Vector3d w;
    for (int i = 0; i < 3; ++i) w[i] = random.Uniform() < 0.1 ? 0.0 : 2.0 * random.Uniform() - 1.0;
    const Eigen::Vector3d filtered = FilterWave(w, previous);
    previous = w;
    energy_in += w.cwiseAbs2();
    energy_out += filtered.cwiseAbs2();
    ASSERT_TRUE((energy_out.array() <= energy_in.array() + 1e-12).all()) << "tick " << n;
  }
  EXPECT_EQ(FilterWave(Eigen::Vector3d::Constant(-1.0), Eigen::Vector3d::Constant(1.0)), Eigen::Vector3d::Zero());
}

// The slave port alone on a stiff spring F_s = k·x (master scale, k = 500 N/m, b·2/ΔT = 1600 N/m so the explicit
// law is stable), driven by a seeded random forward wave; the stage follows its command exactly. Per axis,
// E(n) = Σ_{k<n} (u² − w²)/2·ΔT − k·x(n)²/2 is the energy the slave took from the channel and did not store in the
// spring. The law alone drives it ever lower (the force of the tick's start against the motion over it: k·Δx²/2
// produced per tick); the reservoir books a tick's work one tick late, so E(n) stays above minus the largest work
// of one tick, returned in `tick_work`.
double SlaveOnASpringMinimumEnergy(bool limited, double* tick_work) {
  const WaveVariableParams p = Params();
  const double k = 500.0;
  common::RandomGenerator random(7);
  SlaveWaveReservoir reservoir;
  Eigen::Vector3d p_ST = Eigen::Vector3d::Zero();
  Eigen::Vector3d waves = Eigen::Vector3d::Zero();
  double minimum = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const Eigen::Vector3d x = p_ST.cwiseQuotient(p.scales.slave_meters_per_master_meter);
    const Eigen::Vector3d f_T_S = -(k * x).cwiseQuotient(p.scales.master_newtons_per_tip_newton);
    Eigen::Vector3d u;
    for (int i = 0; i < 3; ++i) u[i] = random.Uniform() < 0.1 ? 0.0 : 2.0 * random.Uniform() - 1.0;
    SlaveWaveOutput out = CalcSlaveWave(p, u, f_T_S);
    if (limited) LimitSlaveWave(p, u, f_T_S, p_ST, &reservoir, &out);
    for (int i = 0; i < 3; ++i) minimum = std::min(minimum, waves[i] - 0.5 * k * x[i] * x[i]);
    waves += 0.5 * (u.cwiseAbs2() - out.w.cwiseAbs2()) * p.period_s;
    const Eigen::Vector3d step = out.v_ST_command * p.period_s;
    const Eigen::Vector3d dx = step.cwiseQuotient(p.scales.slave_meters_per_master_meter);
    *tick_work = std::max(*tick_work, (k * (x + 0.5 * dx)).cwiseProduct(dx).cwiseAbs().maxCoeff());
    p_ST += step;
  }
  return minimum;
}

TEST(WaveVariables, TheSlavesReservoirKeepsASampledSpringPassive) {
  double tick_work = 0.0;
  const double unlimited = SlaveOnASpringMinimumEnergy(false, &tick_work);
  EXPECT_LT(unlimited, -100.0 * tick_work);  // measured −1.38 J against a largest tick of 1.3 mJ
  tick_work = 0.0;
  const double limited = SlaveOnASpringMinimumEnergy(true, &tick_work);
  EXPECT_GE(limited, -tick_work);  // measured −0.59 mJ
}

TEST(WaveVariables, ImpedanceIsValidated) {
  WaveVariableParams p = Params();
  p.impedance = 0.0;
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
