#include "teleop/force_filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::teleop {
namespace {

constexpr double kT = 1e-3;  // 1 kHz loop (docs/models.md §12)

/// Steady-state gain of a filter driven by a sampled sine of angular frequency omega, measured by correlation
/// over whole periods after a settling time.
template <typename Filter>
double MeasuredGain(const Filter& filter, double omega) {
  typename Filter::State state;
  const int settle = 5000, n = 20000;
  double ss = 0.0, sc = 0.0;
  for (int k = 0; k < settle + n; ++k) {
    const double u = std::sin(omega * k * kT);
    const double y = filter.Update(Eigen::Vector3d::Constant(u), &state).x();
    if (k >= settle) {
      ss += y * std::sin(omega * k * kT);
      sc += y * std::cos(omega * k * kT);
    }
  }
  return 2.0 * std::hypot(ss, sc) / n;
}

TEST(FirstOrderLowPass, DcGainStepAndCoefficient) {
  const FirstOrderLowPass f(LowPassParams{50.0, kT, false});
  EXPECT_NEAR(f.coefficient(), 1.0 - std::exp(-2.0 * common::kPi * 50.0 * kT), 1e-15);
  FirstOrderLowPass::State s;
  Eigen::Vector3d y;
  for (int k = 0; k < 1000; ++k) y = f.Update(Eigen::Vector3d(1e-9, -2e-9, 3e-9), &s);
  // 1000 steps = 314 time constants: the residual e^-314 is far below double precision.
  EXPECT_NEAR(y.x(), 1e-9, 1e-24);
  EXPECT_NEAR(y.y(), -2e-9, 1e-24);
  // Step-invariant: after one time constant (T·n = 1/ω_c) the step response is 1 − e^-1 at the sample instants.
  FirstOrderLowPass::State s2;
  const double tau = 1.0 / (2.0 * common::kPi * 50.0);
  const int steps = 100;
  const FirstOrderLowPass g(LowPassParams{1.0 / (2.0 * common::kPi * tau * 1.0), tau / steps, false});
  for (int k = 0; k < steps; ++k) y = g.Update(Eigen::Vector3d::Ones(), &s2);
  EXPECT_NEAR(y.x(), 1.0 - std::exp(-1.0), 1e-12);  // exact discretisation: round-off only
}

TEST(FirstOrderLowPass, PrimingRemovesTheStartupTransient) {
  const FirstOrderLowPass f(LowPassParams{10.0, kT, true});
  FirstOrderLowPass::State s;
  EXPECT_EQ(f.Update(Eigen::Vector3d::Constant(5e-9), &s).x(), 5e-9);
}

TEST(FirstOrderLowPass, FrequencyResponseMatchesSimulation) {
  const FirstOrderLowPass f(LowPassParams{20.0, kT, true});
  const double omega = 2.0 * common::kPi * 20.0;
  // Correlation over 20000 samples of a 20 Hz sine (400 whole periods): leakage-free up to round-off.
  EXPECT_NEAR(MeasuredGain(f, omega), std::abs(f.FrequencyResponse(omega)), 1e-6);
  // Continuous 1/√2 at f_c; the discrete one differs by O(ω_c·T) = 0.13 -> within 5 %.
  EXPECT_NEAR(std::abs(f.FrequencyResponse(omega)), 1.0 / std::sqrt(2.0), 0.05);
}

TEST(ButterworthLowPass2, PrewarpedCutoffIsExactlyMinus3dB) {
  const ButterworthLowPass2 f(LowPassParams{100.0, kT, true});
  const double omega_c = 2.0 * common::kPi * 100.0;
  EXPECT_NEAR(std::abs(f.FrequencyResponse(omega_c)), 1.0 / std::sqrt(2.0), 1e-12);  // prewarping: exact
  EXPECT_NEAR(std::abs(f.FrequencyResponse(0.0)), 1.0, 1e-14);
  // Second order: ≈ −40 dB/decade well above the cutoff (at 400 Hz, below Nyquist warping adds attenuation).
  EXPECT_LT(std::abs(f.FrequencyResponse(4.0 * omega_c)), 1.0 / 16.0);
  EXPECT_NEAR(MeasuredGain(f, omega_c), 1.0 / std::sqrt(2.0), 1e-4);
  ButterworthLowPass2::State s;
  EXPECT_NEAR(f.Update(Eigen::Vector3d::Constant(2.0), &s).x(), 2.0, 1e-14);  // primed steady state
}

TEST(ButterworthLowPass2, RejectsCutoffAboveNyquist) {
  EXPECT_THROW(ButterworthLowPass2(LowPassParams{600.0, kT, true}), common::ValidationError);
  EXPECT_THROW(FirstOrderLowPass(LowPassParams{0.0, kT, true}), common::ValidationError);
}

TEST(MovingAverage, WindowAverageAndZeroAtWindowFrequency) {
  const MovingAverage f(MovingAverageParams{4, kT});
  MovingAverage::State s;
  EXPECT_EQ(f.Update(Eigen::Vector3d::Constant(4.0), &s).x(), 4.0);  // partial window: mean of seen samples
  EXPECT_EQ(f.Update(Eigen::Vector3d::Constant(0.0), &s).x(), 2.0);
  f.Update(Eigen::Vector3d::Constant(0.0), &s);
  f.Update(Eigen::Vector3d::Constant(0.0), &s);
  EXPECT_EQ(f.Update(Eigen::Vector3d::Constant(8.0), &s).x(), 2.0);  // window {0, 0, 0, 8}
  // Zero of the L-sample average at f = 1/(L·T).
  EXPECT_NEAR(std::abs(f.FrequencyResponse(2.0 * common::kPi * 250.0)), 0.0, 1e-15);
  EXPECT_THROW(MovingAverage(MovingAverageParams{0, kT}), common::ValidationError);
  EXPECT_THROW(MovingAverage(MovingAverageParams{MovingAverageParams::kMaxWindow + 1, kT}), common::ValidationError);
}

TEST(MovingAverage, NoDriftOverLongRuns) {
  const MovingAverage f(MovingAverageParams{7, kT});
  MovingAverage::State s;
  Eigen::Vector3d y;
  for (int k = 0; k < 1000000; ++k) y = f.Update(Eigen::Vector3d::Constant(1e-9 * (1 + (k % 3))), &s);
  // Last 7 samples: k = 999993..999999 → (k % 3) = 0,1,2,0,1,2,0 → mean (1+2+3+1+2+3+1)/7 nN. Periodic resum.
  EXPECT_NEAR(y.x(), 1e-9 * 13.0 / 7.0, 1e-22);
}

TEST(ForceFilter, KindsDispatch) {
  ForceFilterParams p;
  const ForceFilter none(p);
  ForceFilter::State s;
  EXPECT_EQ(none.Update(Eigen::Vector3d::Constant(3.0), &s).x(), 3.0);
  p.kind = ForceFilterKind::kButterworth2;
  p.low_pass = LowPassParams{100.0, kT, true};
  const ForceFilter butter(p);
  EXPECT_NEAR(std::abs(butter.FrequencyResponse(2.0 * common::kPi * 100.0)), 1.0 / std::sqrt(2.0), 1e-12);
  p.kind = ForceFilterKind::kFirstOrder;
  p.low_pass.cutoff_hz = 800.0;  // above Nyquist is fine for the first-order filter
  EXPECT_NO_THROW(ForceFilter{p});
}

}  // namespace
}  // namespace nanoteleop::teleop
