#include "teleop/human_operator.h"

#include <cmath>
#include <complex>
#include <cstdio>

#include <gtest/gtest.h>

#include "common/physical_constants.h"
#include "common/validation.h"
#include "teleop/haptic_device.h"
#include "tests/scaling/allocation_counter.h"

namespace nanoteleop::teleop {
namespace {

using Complex = std::complex<double>;
using Eigen::Vector3d;
constexpr double kPi = common::kPi;
constexpr double kDt = 1e-3;

TEST(FixedDelayLineTest, ReturnsTheValuePushedDelayPushesAgo) {
  FixedDelayLine<double> line(5, -1.0);
  EXPECT_EQ(line.delay(), 5);
  for (int k = 0; k < 20; ++k) {
    // Exact: values are copied, never computed.
    EXPECT_EQ(line.Delayed(), k < 5 ? -1.0 : static_cast<double>(k - 5)) << k;
    line.Push(static_cast<double>(k));
  }
}

TEST(HumanOperatorTest, DelayIsRoundedToWholeSamples) {
  HumanOperatorParams params;
  params.feedback_delay = 0.0404;
  EXPECT_EQ(HumanOperator(params, kDt).delay_samples(), 40);
  params.feedback_delay = 0.0;
  EXPECT_EQ(HumanOperator(params, kDt).delay_samples(), 1);  // ≥ 1: no algebraic loop
  EXPECT_EQ(HumanOperator(HumanOperatorParams{}, kDt).MakeState().delayed_force.delay(), 40);
}

// Continuous transfer functions of the header, with G_a and G_f evaluated at `w_neural` (rad/s) and the passive
// terms and delay at `w`. −F_h/x_h at fixed intention.
Complex ExpectedImpedance(const HumanOperatorParams& p, double w, double w_neural, double delay) {
  const Complex s(0.0, w), sn(0.0, w_neural);
  const Complex g_p = p.arm_mass * s * s + p.arm_damping * s + p.arm_stiffness;
  const Complex g_a = 1.0 / (p.activation_time_constant * sn + 1.0);
  const Complex g_f = p.feedback_gain * std::exp(-s * delay) / (sn + p.feedback_pole);
  const Complex pd = p.position_gain + p.velocity_gain * s;
  return (g_p + g_a * pd) / (1.0 + g_f * g_a);
}

// Drives one axis with x_h = X·sin(ωt) (exact ẋ, ẍ supplied), intention fixed at 0, and returns −F̂_h/X̂ from a
// DFT over whole periods after 10 s of transient (slowest closed-loop mode ≈ λ − C = 5 1/s: e^(−50) left).
Complex MeasureImpedance(const HumanOperator& op, double frequency) {
  HumanOperatorState state = op.MakeState();
  const double w = 2 * kPi * frequency;
  const int per_period = static_cast<int>(std::lround(1.0 / (frequency * kDt)));
  const int warmup = 10000, periods = 4;
  const double amplitude = 1e-3;
  Complex force_coefficient = 0.0;
  IntentionSample intention;
  for (int k = 0; k < warmup + periods * per_period; ++k) {
    const double t = k * kDt;
    HandState hand;
    hand.position.z() = amplitude * std::sin(w * t);
    hand.velocity.z() = amplitude * w * std::cos(w * t);
    hand.acceleration.z() = -amplitude * w * w * std::sin(w * t);
    const HumanOperatorOutput out = op.Step(intention, hand, &state);
    if (k >= warmup) force_coefficient += out.f_h_M.z() * std::exp(Complex(0.0, -w * t));
  }
  // x̂ of A·sin(ωt) with the same DFT is A·N/(2j).
  const Complex x_coefficient = amplitude * static_cast<double>(periods * per_period) / Complex(0.0, 2.0);
  return -force_coefficient / x_coefficient;
}

void CheckFrequencyResponse(const HumanOperatorParams& params) {
  const HumanOperator op(params, kDt);
  for (double f : {0.5, 2.0, 5.0, 10.0}) {
    const double w = 2 * kPi * f;
    const double w_warped = 2.0 / kDt * std::tan(w * kDt / 2);
    const Complex measured = MeasureImpedance(op, f);
    const Complex discrete = ExpectedImpedance(params, w, w_warped, op.effective_delay());
    const Complex continuous = ExpectedImpedance(params, w, w, params.feedback_delay);
    const double rel_discrete = std::abs(measured - discrete) / std::abs(discrete);
    const double rel_continuous = std::abs(measured - continuous) / std::abs(continuous);
    std::printf("f = %4.1f Hz  |Z| = %8.3f N/m  arg = %7.4f rad  vs warped %.1e  vs continuous %.1e\n", f,
                std::abs(measured), std::arg(measured), rel_discrete, rel_continuous);
    // Tustin + exact delay: the discrete response *is* the warped continuous one; only rounding of ~1e4 steps and
    // the e^(−50) transient remain.
    EXPECT_LT(rel_discrete, 1e-9) << f;
    // Against the unwarped transfer function: the warping ω_w/ω − 1 ≈ (ωT)²/12 enters through G_a and G_f, each
    // with logarithmic sensitivity |d ln G/d ln ω| ≤ 1, so |ΔZ|/|Z| ≲ 2·(ωT)²/12 × |G_f·G_a|/|1 + G_f·G_a| ×
    // (≤ 2 for the PD term): bound 4·(ωT)²/12.
    EXPECT_LT(rel_continuous, 4.0 * (w * kDt) * (w * kDt) / 12.0) << f;
  }
}

TEST(HumanOperatorTest, ImpedanceMatchesTheBookFormWithoutCnsTracking) {
  HumanOperatorParams params;  // Z_h = G_p/(1 + G_f·G_a) (3.18)
  params.position_gain = 0.0;
  params.velocity_gain = 0.0;
  CheckFrequencyResponse(params);
}

TEST(HumanOperatorTest, ImpedanceWithIntentionTrackingIncludesTheCnsCommand) {
  CheckFrequencyResponse(HumanOperatorParams{});
}

// The operator holds a docs/models.md §12 master; the arm mass is lumped into the device (header comment).
struct CoupledLoop {
  explicit CoupledLoop(const HumanOperatorParams& p) : op(p, kDt), device(MakeDevice(p), kDt) {
    state = op.MakeState();
    hand = device.MakeState(0.0);
  }
  static HapticDeviceParams MakeDevice(const HumanOperatorParams& p) {
    HapticDeviceParams d;
    d.mass += p.arm_mass;
    d.encoder_resolution = 0.0;
    d.travel_lower = -1.0;
    d.travel_upper = 1.0;
    return d;
  }
  double Step(const IntentionSample& intention) {
    HandState h;
    h.position.z() = hand.position;
    h.velocity.z() = hand.velocity;
    h.acceleration.z() = hand.acceleration;  // previous tick's
    const HumanOperatorOutput out = op.Step(intention, h, &state);
    device.Step(out.force_without_inertia.z(), 0.0, &hand);
    return hand.position;
  }
  HumanOperator op;
  HapticDevice device;
  HumanOperatorState state;
  HapticDeviceState hand;
};

double TrackingGain(double frequency, double* phase) {
  CoupledLoop loop{HumanOperatorParams{}};
  const double w = 2 * kPi * frequency, amplitude = 0.01;
  const int per_period = static_cast<int>(std::lround(1.0 / (frequency * kDt)));
  const int warmup = 5000, periods = 4;
  Complex x_coefficient = 0.0;
  for (int k = 0; k < warmup + periods * per_period; ++k) {
    const double t = k * kDt;
    IntentionSample intention;
    intention.position.z() = amplitude * std::sin(w * t);
    intention.velocity.z() = amplitude * w * std::cos(w * t);
    const double x = loop.Step(intention);
    if (k >= warmup) x_coefficient += x * std::exp(Complex(0.0, -w * (t + kDt)));  // x at the end of the tick
  }
  const Complex ratio = x_coefficient / (amplitude * periods * per_period / Complex(0.0, 2.0));
  *phase = std::arg(ratio);
  return std::abs(ratio);
}

TEST(HumanOperatorTest, TracksASlowIntentionWithinTheHumanBandwidth) {
  double phase = 0.0;
  const double slow = TrackingGain(0.5, &phase);
  std::printf("0.5 Hz: |x/x_i| = %.5f, phase = %.4f rad\n", slow, phase);
  // The DC gain is exactly 1 (H_v has unit DC gain; spring and PD both act on the error); at 0.5 Hz the gain
  // deviates by < 1 % and the phase is the voluntary filter's lag ω·2/ω_v = 0.2 rad plus a small loop lag.
  EXPECT_NEAR(slow, 1.0, 0.02);
  EXPECT_NEAR(phase, -2 * kPi * 0.5 * 2.0 / (2 * kPi * 5.0), 0.05);
  double gain_3db = 0.0;
  for (double f = 0.5; f <= 30.0; f += 0.5) {
    double ph = 0.0;
    if (TrackingGain(f, &ph) >= std::sqrt(0.5)) gain_3db = f;
  }
  const double fast = TrackingGain(25.0, &phase);
  std::printf("highest frequency with |x/x_i| >= -3 dB: %.1f Hz; 25 Hz: |x/x_i| = %.3f\n", gain_3db, fast);
  // Ch. 3: human motor bandwidth 1–10 Hz (reflexes up to 10 Hz).
  EXPECT_GE(gain_3db, 2.0);
  EXPECT_LE(gain_3db, 10.0);
  EXPECT_LT(fast, 0.5);
}

TEST(HumanOperatorTest, MinimumJerkApproachIsFollowedAndSettles) {
  CoupledLoop loop{HumanOperatorParams{}};
  IntentionScript script(Vector3d::Zero());
  script.Approach(Vector3d(0, 0, -0.02), 1.0).Hold(1.0);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const IntentionSample s = script.Sample((k + 1) * kDt);
    const double x = loop.Step(s);
    worst = std::max(worst, std::abs(x - s.position.z()));
  }
  std::printf("min-jerk 20 mm in 1 s: worst tracking error %.3f mm, final error %.2e m\n", worst * 1e3,
              loop.hand.position + 0.02);
  // The error is dominated by the voluntary filter's lag 2/ω_v = 64 ms at the peak velocity 15/8·20 mm/1 s:
  // 2.4 mm; allow 25 % on top for the mechanical loop.
  EXPECT_LT(worst, 1.25 * 1.875 * 0.02 * 2.0 / (2 * kPi * 5.0));
  EXPECT_NEAR(loop.hand.position, -0.02, 1e-5);      // settled after 1 s of hold
}

TEST(HumanOperatorTest, StepDoesNotAllocateAndRejectsNonFinite) {
  const HumanOperator op(HumanOperatorParams{}, kDt);
  HumanOperatorState state = op.MakeState();
  IntentionSample intention;
  HandState hand;
  const long before = testing::g_allocation_count.load();
  for (int k = 0; k < 1000; ++k) {
    hand.position.setConstant(1e-3 * std::sin(0.01 * k));
    op.Step(intention, hand, &state);
  }
  EXPECT_EQ(testing::g_allocation_count.load(), before);
  const Vector3d activation = state.activation;
  hand.velocity.x() = NAN;
  EXPECT_EQ(op.Step(intention, hand, &state).status, OperatorStatus::kNonFiniteInput);
  EXPECT_EQ(state.activation, activation);
}

TEST(HumanOperatorTest, Validation) {
  HumanOperatorParams params;
  params.feedback_gain = 20.0;
  try {
    params.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(),
                 "human_operator.feedback_gain (20 1/s) must be < feedback_pole (10 1/s) (neural loop gain C/λ < 1)");
  }
  params = {};
  params.activation_time_constant = 0.0;
  EXPECT_THROW(HumanOperator(params, kDt), common::ValidationError);
  EXPECT_THROW(HumanOperator(HumanOperatorParams{}, -1.0), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::teleop
