#include "actuators/piezo_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

using common::kPi;

// Unit-step response from rest, textbook closed forms (written independently of the Φ formula).
double ClosedFormStep(double zeta, double omega, double t) {
  const double sigma = zeta * omega;
  if (zeta < 1.0) {
    const double wd = omega * std::sqrt(1.0 - zeta * zeta);
    return 1.0 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t));
  }
  if (zeta == 1.0) return 1.0 - std::exp(-omega * t) * (1.0 + omega * t);
  const double mu = omega * std::sqrt(zeta * zeta - 1.0);
  const double s1 = -sigma + mu;
  const double s2 = -sigma - mu;
  return 1.0 + (s2 * std::exp(s1 * t) - s1 * std::exp(s2 * t)) / (s1 - s2);
}

// Exact ZOH stepping of a held unit step equals the continuous step response at every tick. Tolerance: the
// recursion is a contraction; 2000 steps of round-off (~1e-16 each) → 1e-12 of the unit step.
TEST(PiezoDynamicsTest, StepResponseMatchesClosedForm) {
  for (double zeta : {0.0, 0.05, 0.7, 1.0, 3.0, 50.0}) {
    SecondOrderParams p;
    p.natural_frequency = 500.0;
    p.damping_ratio = zeta;
    const double omega = 2 * kPi * p.natural_frequency;
    const double dt = 1e-5;
    const SecondOrderStepper stepper(p, dt);
    SecondOrderState s;
    for (int k = 1; k <= 2000; ++k) {
      ASSERT_EQ(stepper.Step(1.0, &s), PiezoStatus::kOk);
      if (k % 100 == 0) {
        EXPECT_NEAR(s.position, ClosedFormStep(zeta, omega, k * dt), 1e-12) << zeta << " " << k;
      }
    }
  }
}

// Φ is continuous through ζ = 1 (the three branches agree): ζ = 1 ± 1e-7 differs from ζ = 1 by O(Δζ)·|∂Φ/∂ζ| ≲
// 1e-7·ωt·(entries); tolerance 1e-6 of each entry's scale (1, t, ω²t).
TEST(PiezoDynamicsTest, TransitionContinuousAtCriticalDamping) {
  SecondOrderParams p;
  const double t = 1e-3;
  const double omega = 2 * kPi * p.natural_frequency;
  p.damping_ratio = 1.0;
  const Eigen::Matrix2d critical = CalcSecondOrderTransition(p, t);
  for (double zeta : {1.0 - 1e-7, 1.0 + 1e-7, 1.0 + 1e-12}) {
    p.damping_ratio = zeta;
    const Eigen::Matrix2d phi = CalcSecondOrderTransition(p, t);
    EXPECT_NEAR(phi(0, 0), critical(0, 0), 1e-6);
    EXPECT_NEAR(phi(0, 1), critical(0, 1), 1e-6 * t);
    EXPECT_NEAR(phi(1, 0), critical(1, 0), 1e-6 * omega * omega * t);
    EXPECT_NEAR(phi(1, 1), critical(1, 1), 1e-6);
  }
  // Φ(0) = I, and the semigroup property Φ(2t) = Φ(t)² to round-off.
  p.damping_ratio = 0.3;
  EXPECT_TRUE(CalcSecondOrderTransition(p, 0.0).isApprox(Eigen::Matrix2d::Identity(), 1e-15));
  const Eigen::Matrix2d a = CalcSecondOrderTransition(p, t);
  EXPECT_TRUE((a * a).isApprox(CalcSecondOrderTransition(p, 2 * t), 1e-12));
}

// The derivative (for CVODE) agrees with the exact step: RK4 over the same ZOH input, dt·ω = 0.03 → truncation
// (ωdt)^5/120 ≈ 2e-10 per step, ×1000 steps → 1e-7 of the 1 µm amplitude (observed far smaller).
TEST(PiezoDynamicsTest, DerivativeConsistentWithStepper) {
  SecondOrderParams p;  // 500 Hz, ζ = 0.7 (docs/models.md §12)
  const double dt = 1e-5;
  const SecondOrderStepper stepper(p, dt);
  SecondOrderState exact, rk;
  for (int k = 0; k < 1000; ++k) {
    const double u = 1e-6 * std::sin(2 * kPi * 300.0 * k * dt);
    stepper.Step(u, &exact);
    const auto add = [](const SecondOrderState& s, const SecondOrderState& d, double h) {
      return SecondOrderState{s.position + h * d.position, s.velocity + h * d.velocity};
    };
    const SecondOrderState k1 = CalcSecondOrderDerivative(p, rk, u);
    const SecondOrderState k2 = CalcSecondOrderDerivative(p, add(rk, k1, 0.5 * dt), u);
    const SecondOrderState k3 = CalcSecondOrderDerivative(p, add(rk, k2, 0.5 * dt), u);
    const SecondOrderState k4 = CalcSecondOrderDerivative(p, add(rk, k3, dt), u);
    rk.position += dt / 6 * (k1.position + 2 * k2.position + 2 * k3.position + k4.position);
    rk.velocity += dt / 6 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
  }
  EXPECT_NEAR(exact.position, rk.position, 1e-7 * 1e-6);
  SecondOrderState untouched{1.0, 2.0};
  EXPECT_EQ(stepper.Step(std::numeric_limits<double>::infinity(), &untouched), PiezoStatus::kNonFiniteInput);
  EXPECT_EQ(untouched.position, 1.0);
}

TEST(PiezoDynamicsTest, Validation) {
  SecondOrderParams p;
  p.natural_frequency = 0.0;
  try {
    p.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "piezo_dynamics.natural_frequency (0 Hz) must be > 0");
  }
  EXPECT_THROW(SecondOrderStepper(SecondOrderParams{}, -1e-4), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::actuators
