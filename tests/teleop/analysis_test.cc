#include "teleop/analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace nanoteleop::teleop {
namespace {

// --- V17 (docs/models.md §11): Colgate–Schenkel and Abbott–Okamura ----------------------------------------------

TEST(StabilityBounds, V17ColgateSchenkel) {
  // Closed forms; tolerances are round-off.
  EXPECT_NEAR(CalcColgateSchenkelMaxStiffness(2.0, 1e-3), 4000.0, 1e-9);
  EXPECT_NEAR(CalcColgateSchenkelMaxStiffness(0.01, 1e-3), 20.0, 1e-12);
  EXPECT_NEAR(CalcColgateSchenkelMaxStiffness(2.0, 1e-4), 40000.0, 1e-8);
  EXPECT_NEAR(CalcColgateSchenkelMaxStiffness(2.0, 1e-3, 0.5), 3000.0, 1e-9);  // |B| eats damping
  // Abbott–Okamura: Omni-class Δ = 0.055 mm, f_c = 0.05 N → 2f_c/Δ = 1818 N/m < 2b/T.
  EXPECT_NEAR(CalcAbbottOkamuraMaxStiffness(2.0, 1e-3, 0.05, 0.055e-3), 2 * 0.05 / 0.055e-3, 1e-9);
  EXPECT_NEAR(CalcAbbottOkamuraMaxStiffness(2.0, 1e-3, 1.0, 0.055e-3), 4000.0, 1e-9);
}

/// Device mass m, physical damping b, ZOH virtual spring F = −K·x(kT) held over each period T; the mass–damper is
/// integrated exactly over each period (ZOH discretisation). Returns max|x| over the first and the last second.
struct Envelope {
  double first = 0.0, last = 0.0;
};
Envelope SimulateSampledWall(double m, double b, double k, double t_period, double duration) {
  const double a = b / m, e = std::exp(-a * t_period);
  double x = 1e-3, v = 0.0;  // 1 mm into the wall, at rest
  const int n = static_cast<int>(duration / t_period);
  const int window = static_cast<int>(1.0 / t_period);
  Envelope env;
  for (int i = 0; i < n; ++i) {
    const double f = -k * x;  // sampled and held
    const double x_next = x + (1 - e) / a * v + (t_period / a - (1 - e) / (a * a)) * f / m;
    v = e * v + (1 - e) / a * f / m;
    x = x_next;
    if (i < window) env.first = std::max(env.first, std::abs(x));
    if (i >= n - window) env.last = std::max(env.last, std::abs(x));
  }
  return env;
}

/// Exact stability limit of the same loop: spectral radius of the 2×2 closed-loop ZOH map = 1 (bisection).
double ExactSampledWallLimit(double m, double b, double t_period) {
  const auto rho = [&](double k) {
    const double a = b / m, e = std::exp(-a * t_period);
    const double a11 = 1 - k / m * (t_period / a - (1 - e) / (a * a)), a12 = (1 - e) / a;
    const double a21 = -k / m * (1 - e) / a, a22 = e;
    const Complex tr = a11 + a22, det = a11 * a22 - a12 * a21;
    const Complex d = std::sqrt(tr * tr / 4.0 - det);
    return std::max(std::abs(tr / 2.0 + d), std::abs(tr / 2.0 - d));
  };
  double lo = 1.0, hi = 1e7;
  while (hi - lo > 1e-9 * hi) ((rho(0.5 * (lo + hi)) < 1.0) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

TEST(StabilityBounds, ColgateSchenkelConfirmedBySampledWallSimulation) {
  const double m = 0.2, b = 2.0, t_period = 1e-3;
  const double k_passive = CalcColgateSchenkelMaxStiffness(b, t_period);
  // What is compared: the passivity bound 2b/T is sufficient; the exact discrete stability limit of a mass with
  // damping b is slightly higher, by O(b·T/m) = 1 % here. Measured: 4006.7 N/m.
  const double k_exact = ExactSampledWallLimit(m, b, t_period);
  std::printf("sampled wall: 2b/T = %.1f N/m, exact discrete limit = %.2f N/m\n", k_passive, k_exact);
  EXPECT_GT(k_exact, k_passive);
  EXPECT_LT(k_exact, k_passive * (1.0 + b * t_period / m));
  // Below the passivity bound by 5 %: decays (spectral radius 0.99974 → ×0.27 over 5 s).
  const Envelope below = SimulateSampledWall(m, b, 0.95 * k_passive, t_period, 6.0);
  EXPECT_LT(below.last, below.first);
  // 20 % above: grows (radius 1.00098 → ×135 over 5 s); threshold ×10 leaves a wide margin.
  const Envelope above = SimulateSampledWall(m, b, 1.2 * k_passive, t_period, 6.0);
  EXPECT_GT(above.last, 10.0 * above.first);
}

// --- V18: coupled stability of the force-reflecting servo ------------------------------------------------------

TEST(StabilityBounds, V18CoupledStabilityInterval) {
  const auto i1 = CalcCoupledStabilityInterval(0.2, 2.0, 300.0, 1e-3);
  EXPECT_NEAR(i1.upper, 2023.0, 1e-9);  // 2000 + 20 + 3 exactly
  EXPECT_NEAR(i1.lower, -300.0, 0.0);
  EXPECT_NEAR(CalcCoupledStabilityInterval(0.2, 2.0, 300.0, 5e-3).upper, 435.0, 1e-9);  // 400 + 20 + 15
  // Consistent with Routh on the characteristic cubic on either side of the bound.
  const double m = 0.2, b = 2.0, k_h = 300.0, tau = 1e-3;
  for (const double k : {0.999 * i1.upper, 1.001 * i1.upper}) {
    EXPECT_EQ(IsHurwitzCubic(m * tau, m + b * tau, b + k_h * tau, k_h + k), k < i1.upper) << k;
  }
  EXPECT_FALSE(IsHurwitzCubic(m * tau, m + b * tau, b + k_h * tau, k_h - 301.0));
}

/// m·ẍ + b·ẋ + k_h·x = −f,  τ·ḟ + f = K·x  (rendered stiffness K through a first-order lag), RK4 at τ/50.
Envelope SimulateCoupled(double m, double b, double k_h, double tau, double k, double duration) {
  std::array<double, 3> y{1e-3, 0.0, k * 1e-3};  // x, v, f: displaced 1 mm, lag settled
  const auto f = [&](const std::array<double, 3>& s) {
    return std::array<double, 3>{s[1], (-b * s[1] - k_h * s[0] - s[2]) / m, (k * s[0] - s[2]) / tau};
  };
  const double h = tau / 50.0;
  const int n = static_cast<int>(duration / h), window = static_cast<int>(1.0 / h);
  Envelope env;
  for (int i = 0; i < n; ++i) {
    const auto k1 = f(y);
    std::array<double, 3> t;
    for (int j = 0; j < 3; ++j) t[j] = y[j] + 0.5 * h * k1[j];
    const auto k2 = f(t);
    for (int j = 0; j < 3; ++j) t[j] = y[j] + 0.5 * h * k2[j];
    const auto k3 = f(t);
    for (int j = 0; j < 3; ++j) t[j] = y[j] + h * k3[j];
    const auto k4 = f(t);
    for (int j = 0; j < 3; ++j) y[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    if (i < window) env.first = std::max(env.first, std::abs(y[0]));
    if (i >= n - window) env.last = std::max(env.last, std::abs(y[0]));
  }
  return env;
}

TEST(StabilityBounds, V18ConfirmedBySimulation) {
  for (const double tau : {1e-3, 5e-3}) {
    const double k_max = CalcCoupledStabilityInterval(0.2, 2.0, 300.0, tau).upper;
    // 5 % below: the dominant pair has Re ≈ −0.24 /s (τ = 1 ms) → decays ×0.3 over 5 s.
    const Envelope below = SimulateCoupled(0.2, 2.0, 300.0, tau, 0.95 * k_max, 6.0);
    // 20 % above: Re ≈ +0.98 /s (1 ms), +0.90 /s (5 ms) → grows > ×80 over 5 s; we require ×10.
    const Envelope above = SimulateCoupled(0.2, 2.0, 300.0, tau, 1.2 * k_max, 6.0);
    std::printf("tau = %g s: K_max = %.1f N/m; growth over 5 s: %.3g (0.95 K_max), %.3g (1.2 K_max)\n", tau, k_max,
                below.last / below.first, above.last / above.first);
    EXPECT_LT(below.last, below.first) << tau;
    EXPECT_GT(above.last, 10.0 * above.first) << tau;
  }
  // The lower bound: K < −k_h makes the master itself jump (monotone divergence).
  const Envelope snap = SimulateCoupled(0.2, 2.0, 300.0, 1e-3, -1.2 * 300.0, 3.0);
  EXPECT_GT(snap.last, 10.0 * snap.first);
}

// --- four-channel transparency ------------------------------------------------------------------------------------

std::vector<ImpedanceFunction> AfmEnvironments() {
  // Tip-scale environments: contact through a soft lever (0.2 N/m), a stiff lever (40 N/m), a 2 N/m spring with
  // viscous damping 1e-5 N·s/m.
  return {[](Complex s) { return 0.2 / s; }, [](Complex s) { return 40.0 / s; },
          [](Complex s) { return 2.0 / s + 1e-5; }};
}

TEST(FourChannel, ExactTransparencyGainsGiveTheScaledIdeal) {
  const FourChannelModel model;
  for (const double omega : {1.0, 100.0, 1e4}) {
    const HybridParameters h = CalcFourChannelH(model, Complex(0.0, omega));
    // Round-off of the cancellation Z_cm·Z_cs + C1·C4 (terms ~|Z_cm·Z_cs|) relative to D.
    EXPECT_LT(std::abs(h.h11), 1e-12 * std::abs(Complex(0.2 * omega, 100.0 / omega)));
    EXPECT_NEAR(std::abs(h.h12 / 1e8 - 1.0), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(h.h21 / -1e-6 - 1.0), 0.0, 1e-12);
    EXPECT_LT(std::abs(h.h22), 1e-12);
  }
  const auto grid = LogFrequencyGrid(0.1, 1e4, 200);
  EXPECT_LT(CalcTransparencyError(AsHybridFunction(model), AfmEnvironments(), 1e-6, 1e8, grid).max_error, 1e-9);
}

TEST(FourChannel, SlaveObserverGivesDeviceImpedanceAndScaledForceAtLowFrequency) {
  // C1 = α_p(C_s + b_s), C2 = α_f·H_f, C3 = 0, C4 = −C_m/α_p, C5 = −Q (analysis.h (c)). At ω = 1e-3 rad/s, far
  // below every corner (Q, H_f, the servo's K_s/B_s), h12 → α_f, h21 → −α_p, h22 → 0, h11 → Z_m: tolerances 1e-4
  // relative (the first-order terms ω/ω_corner ≤ 1e-4) and h22 against 1/(Z_s + C_s) of the plain servo.
  FourChannelModel model;
  model.slave_force_observer_rad_s = 2 * std::numbers::pi * 200.0;
  model.force_lag_s = 1.0 / (2 * std::numbers::pi * 200.0);
  const Complex s(0.0, 1e-3);
  const HybridParameters h = CalcFourChannelH(model, s);
  EXPECT_NEAR(std::abs(h.h12 / model.alpha_f - 1.0), 0.0, 1e-4);
  EXPECT_NEAR(std::abs(h.h21 / model.alpha_p + 1.0), 0.0, 1e-4);
  const Complex servo = model.slave_mass * s + model.slave_damping + model.slave_pd_damping + model.slave_pd_stiffness / s;
  EXPECT_LT(std::abs(h.h22), 1e-4 * std::abs(1.0 / servo));
  EXPECT_NEAR(h.h11.real(), model.master_damping, 1e-4 * model.master_damping);
  EXPECT_EQ(CalcPoleCondition(model), PoleCondition::kAssumed);
}

TEST(FourChannel, RealisedTransparencyWithinFivePercentBelowSlaveBandwidth) {
  FourChannelModel model;
  const double omega_bw =
      CalcSlaveServoBandwidth(model.slave_mass, model.slave_damping, model.slave_pd_stiffness, model.slave_pd_damping);
  // Realisation: force filter H_f (first order) on C2 and C3 at 50× the slave bandwidth; accelerations measured
  // (ω_a = 0). The force lag contributes ≈ ω·τ_f = 2 % at ω_bw.
  model.force_lag_s = 1.0 / (50.0 * omega_bw);
  const auto below = LogFrequencyGrid(omega_bw / 100.0, omega_bw, 200);
  const auto r = CalcTransparencyError(AsHybridFunction(model), AfmEnvironments(), 1e-6, 1e8, below);
  const auto far = CalcTransparencyError(AsHybridFunction(model), AfmEnvironments(), 1e-6, 1e8,
                                         LogFrequencyGrid(20.0 * omega_bw, 50.0 * omega_bw, 20));
  constexpr double kTwoPi = 2.0 * 3.141592653589793;
  std::printf("four-channel: slave bandwidth %.1f Hz; H_f at 50x: max error below it %.4f (at %.1f Hz, env %d); "
              "at 20–50x bandwidth %.3f\n",
              omega_bw / kTwoPi, r.max_error, r.omega_at_max / kTwoPi, r.environment_at_max, far.max_error);
  EXPECT_LT(r.max_error, 0.05);    // the acceptance criterion of issue 4
  EXPECT_GT(far.max_error, 0.05);  // and it is not trivially met at every frequency
  // Finding (reported, asserted only as "worse"): estimating the accelerations with a filtered differentiator at
  // the same 50× costs far more, because the master-mass cancellation Ẑ_m ≈ Z_m must hold to ~1e-2·α_f·α_p·|Z_e|
  // and the soft-lever environment is tiny next to m_m·ω.
  FourChannelModel filtered = model;
  filtered.acceleration_filter_rad_s = 50.0 * omega_bw;
  const auto rf = CalcTransparencyError(AsHybridFunction(filtered), AfmEnvironments(), 1e-6, 1e8, below);
  std::printf("four-channel: + acceleration filter at 50x: max error below bandwidth %.4f (env %d)\n", rf.max_error,
              rf.environment_at_max);
  EXPECT_GT(rf.max_error, r.max_error);
  // A 10 % error in the model masses breaks transparency below the bandwidth.
  model.mass_error = 0.1;
  EXPECT_GT(CalcTransparencyError(AsHybridFunction(model), AfmEnvironments(), 1e-6, 1e8, below).max_error, 0.05);
  EXPECT_EQ(CalcPoleCondition(model), PoleCondition::kAssumed);
}

// --- Llewellyn verdicts and h-parameters of the 2-channel schemes ----------------------------------------------

TEST(Llewellyn, ForceReflectingWithLagFailsAbsoluteStability) {
  ForceReflectingModel model;
  model.ideal_position_slave = true;
  model.position_lag_s = 0.5e-3;  // stiff piezo with a small lag
  model.force_lag_s = 1e-3;       // H_f
  const auto grid = LogFrequencyGrid(0.1, 1e5, 300);
  const auto r = CheckLlewellyn(AsHybridFunction(model), grid, CalcPoleCondition(model));
  EXPECT_EQ(r.pole_condition, PoleCondition::kVerifiedByStructure);
  EXPECT_EQ(r.verdict, LlewellynVerdict::kNotAbsolutelyStable);
  // h22 = 0 → η = cos(phase(H_f·G_p)), so the margin is cos φ − 1 < 0 at every ω > 0; most negative at the top.
  const Complex s(0.0, grid.back());
  const Complex hg = 1.0 / ((1e-3 * s + 1.0) * (0.5e-3 * s + 1.0));
  EXPECT_NEAR(r.min_margin, std::cos(std::arg(hg)) - 1.0, 1e-9);
  // Without lags it is the marginal ideal plus a passive h11: marginal.
  model.position_lag_s = 0.0;
  model.force_lag_s = 0.0;
  EXPECT_EQ(CheckLlewellyn(AsHybridFunction(model), grid, CalcPoleCondition(model)).verdict,
            LlewellynVerdict::kMarginal);
}

TEST(HParameters, ForceReflectingTransmittedImpedanceMatchesSection93a) {
  const ForceReflectingModel m;
  for (const double omega : {10.0, 1000.0}) {
    const Complex s(0.0, omega);
    const Complex z_e = 0.2 / s;
    const Complex c_s = m.servo_damping + m.servo_stiffness / s;
    const Complex z_s = m.slave_mass * s + m.slave_damping;
    // Z_t = Z_m + b_v + α_f·α_p·Z_e·C_s/(Z_s + C_s + Z_e)  (§9.3(a), with Z_m including b_v)
    const Complex expected = m.master_mass * s + m.master_damping + m.virtual_damping +
                             m.alpha_f * m.alpha_p * z_e * c_s / (z_s + c_s + z_e);
    EXPECT_NEAR(std::abs(TransmittedImpedance(CalcForceReflectingH(m, s), z_e) / expected - 1.0), 0.0, 1e-12);
  }
}

TEST(HParameters, PositionPositionAndVirtualCouplingStructure) {
  PositionPositionModel pp;
  pp.master_pd_stiffness = 1e8 * 1e-6 * pp.slave_pd_stiffness;  // K_m = α_f·α_p·K_s
  const HybridParameters h = CalcPositionPositionH(pp, Complex(0.0, 1e-3));  // near DC
  EXPECT_NEAR(std::abs(h.h12 / 1e8 - 1.0), 0.0, 1e-3);  // force scale K_m/(α_p·K_s); O(ω·B/K) at ω = 1e-3
  EXPECT_EQ(CalcPoleCondition(pp), PoleCondition::kVerifiedByStructure);
  pp.slave_pd_stiffness = -1.0;
  EXPECT_EQ(CalcPoleCondition(pp), PoleCondition::kViolated);
  // Virtual coupling with γ = 1 and no spring: h12 = α_f (plus the coupling path, here 0).
  VirtualCouplingModel vc;
  vc.coupling_stiffness = 0.0;
  vc.coupling_damping = 0.0;
  vc.feedforward_fraction = 1.0;
  EXPECT_NEAR(std::abs(CalcVirtualCouplingH(vc, Complex(0.0, 10.0)).h12 - 1e8), 0.0, 1e-6);
  // The coupling bounds the felt stiffness: with a rigid environment Z_t → Z_m + C_vc·Z_s/Z_cs + coupling path;
  // at low frequency the felt stiffness is ≈ K_vc in series, never above K_vc + α_f·α_p·γ·k_e.
  vc.coupling_stiffness = 300.0;
  vc.feedforward_fraction = 0.0;
  const Complex s(0.0, 0.1);
  const Complex z_t = TransmittedImpedance(CalcVirtualCouplingH(vc, s), 1e6 / s);
  EXPECT_LT(std::abs(z_t * s), 300.0 * 1.01);
}

// --- Z-width -------------------------------------------------------------------------------------------------------

TEST(ZWidth, ModesOfSection101) {
  ZWidthParams p;
  p.device_mass = 0.1;
  p.device_damping = 0.5;
  p.sample_period_s = 1e-3;
  EXPECT_NEAR(CalcZWidthMaxStiffness(p), 1000.0, 1e-9);  // 2b/T
  const double omega = 10.0;
  EXPECT_NEAR(std::abs(CalcZMin(p, omega) - Complex(0.5, 1.0)), 0.0, 1e-15);
  // Closed-loop impedance: apparent impedance ÷ (1 + K_F); the wall works against b/(1 + K_F) → K_max ÷ 3.
  ZWidthParams c = p;
  c.mode = MasterControlMode::kClosedLoopImpedance;
  c.force_gain = 2.0;
  EXPECT_NEAR(std::abs(CalcZMin(c, omega) - Complex(0.5, 1.0) / 3.0), 0.0, 1e-15);
  EXPECT_NEAR(CalcZWidthMaxStiffness(c), 1000.0 / 3.0, 1e-9);
  // Admittance: free motion feels the virtual admittance well inside the inner-loop bandwidth, and the stiff end
  // is the inner loop; a non-backdrivable device (b_d = 20 N·s/m) allows K_p = 2(b_d − K_d)/T = 36 kN/m.
  ZWidthParams a = p;
  a.mode = MasterControlMode::kClosedLoopAdmittance;
  a.device_damping = 20.0;
  a.inner_stiffness = 1e5;
  a.inner_damping = 2.0;
  EXPECT_NEAR(CalcZWidthMaxStiffness(a), 36000.0, 1e-6);
  const Complex z_v(a.virtual_damping, a.virtual_mass * 1.0);
  EXPECT_LT(std::abs(CalcZMin(a, 1.0) / z_v - 1.0), 0.02);  // |Z_v/C_p| ≈ 5/36000·ω... small at 1 rad/s
  const auto points = CalcZWidth(p, LogFrequencyGrid(1.0, 1000.0, 30));
  ASSERT_EQ(points.size(), 30u);
  EXPECT_GT(points.front().ratio, points.back().ratio);  // the width shrinks with frequency (K/s fades)
}

}  // namespace
}  // namespace nanoteleop::teleop
