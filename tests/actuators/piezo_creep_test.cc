#include "actuators/piezo_creep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

// V13 (docs/models.md §11): +γ of the t0 value per decade after 0.1 s (1–2 % for γ = 0.01–0.02). Closed form: log10 of
// exact powers of ten, a few ulps.
TEST(PiezoCreepTest, V13LogarithmicLaw) {
  for (double gamma : {0.01, 0.015, 0.02}) {
    LogCreepParams p;
    p.creep_factor = gamma;
    EXPECT_NEAR(CalcLogCreepFactor(p, 0.1), 1.0, 1e-15);
    EXPECT_NEAR(CalcLogCreepFactor(p, 1.0) - CalcLogCreepFactor(p, 0.1), gamma, 1e-14);
    EXPECT_NEAR(CalcLogCreepFactor(p, 100.0) - CalcLogCreepFactor(p, 10.0), gamma, 1e-14);
    EXPECT_NEAR(CalcLogCreepFactor(p, 0.01), 1.0, 1e-15);  // before t0: held at the t0 value
    EXPECT_EQ(CalcLogCreepFactor(p, -1.0), 0.0);           // step not yet applied
  }
}

// Superposition over a step history, recomputed term by term.
TEST(PiezoCreepTest, StepHistorySuperposition) {
  const LogCreepParams p;  // γ = 0.015
  const std::vector<CreepStep> steps = {{0.0, 10e-6}, {5.0, -4e-6}, {20.0, 1e-6}};
  const double t = 50.0;
  const double expected = 10e-6 * (1 + 0.015 * std::log10(50.0 / 0.1)) - 4e-6 * (1 + 0.015 * std::log10(45.0 / 0.1)) +
                          1e-6 * (1 + 0.015 * std::log10(30.0 / 0.1));
  EXPECT_NEAR(CalcLogCreepResponse(p, steps, t), expected, 1e-20);
  // At t = 5.05 s the second step is 0.05 s old (< t0): it counts with its t0 value, the third not at all.
  EXPECT_NEAR(CalcLogCreepResponse(p, steps, 5.05), 10e-6 * (1 + 0.015 * std::log10(50.5)) - 4e-6, 1e-20);
}

// Issue bar: the fitted chain follows the log law within 10 % of the per-decade creep (0.1·γ) over 0.1–1000 s,
// both pointwise and as the increment over each decade. Checked on a grid 4× denser than the fit samples.
TEST(PiezoCreepTest, FittedChainFollowsLogLaw) {
  for (double gamma : {0.01, 0.015, 0.02}) {
    LogCreepParams law;
    law.creep_factor = gamma;
    const KelvinVoigtCreepParams chain = FitKelvinVoigtCreep(law);
    EXPECT_NO_THROW(chain.ValidateOrThrow());
    EXPECT_GE(chain.element_count, 3);
    double max_error = 0.0, max_decade_error = 0.0;
    for (int s = 0; s <= 800; ++s) {
      const double t = 0.1 * std::pow(10.0, 4.0 * s / 800);
      const double law_value = 1.0 + gamma * std::log10(t / 0.1);
      max_error = std::max(max_error, std::abs(CalcKelvinVoigtStepResponse(chain, t) - law_value));
      if (t <= 100.0 * (1 + 1e-12)) {
        const double decade = CalcKelvinVoigtStepResponse(chain, 10 * t) - CalcKelvinVoigtStepResponse(chain, t);
        max_decade_error = std::max(max_decade_error, std::abs(decade - gamma));
      }
    }
    std::cout << "Kelvin-Voigt fit gamma=" << gamma << ": " << chain.element_count << " elements, max error "
              << 100.0 * max_error / gamma << " % of the per-decade creep, per-decade increment error "
              << 100.0 * max_decade_error / gamma << " %\n";
    EXPECT_LT(max_error, 0.1 * gamma);
    EXPECT_LT(max_decade_error, 0.1 * gamma);
  }
  // Can fail: a chain fitted for γ = 0.01 does not follow a γ = 0.02 law.
  LogCreepParams low;
  low.creep_factor = 0.01;
  const KelvinVoigtCreepParams chain = FitKelvinVoigtCreep(low);
  EXPECT_GT(std::abs(CalcKelvinVoigtStepResponse(chain, 1000.0) - (1 + 0.02 * 4)), 0.1 * 0.02);
  // γ = 0: no creep.
  LogCreepParams none;
  none.creep_factor = 0.0;
  const KelvinVoigtCreepParams identity = FitKelvinVoigtCreep(none);
  EXPECT_EQ(identity.element_count, 0);
  EXPECT_EQ(identity.instantaneous_gain, 1.0);
}

KelvinVoigtCreepParams TwoElements() {
  KelvinVoigtCreepParams p;
  p.instantaneous_gain = 0.9;
  p.element_count = 2;
  p.stiffness = {20.0, 50.0};  // compliances 0.05, 0.02
  p.damping = {20.0, 5000.0};  // τ = 1 s, 100 s
  return p;
}

// Exact ZOH step: a held unit input reproduces the closed-form step response at every tick (round-off of
// 10^4 recursions, ~1e-12); a ramp input is compared with RK4 on the derivative (dt = 1 ms, τ >= 1 s:
// truncation (dt/τ)^4 ~ 1e-12 relative).
TEST(PiezoCreepTest, StepperIsExactAndDerivativeConsistent) {
  const KelvinVoigtCreepParams p = TwoElements();
  const double dt = 1e-3;
  const KelvinVoigtCreepStepper stepper(p, dt);
  KelvinVoigtCreepState state;
  double y = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    ASSERT_EQ(stepper.Step(1.0, &state, &y), PiezoStatus::kOk);
    if (k % 1000 == 0) {
      EXPECT_NEAR(y, CalcKelvinVoigtStepResponse(p, k * dt), 1e-12) << k;
    }
  }
  EXPECT_NEAR(CalcKelvinVoigtStepResponse(p, 0.0), 0.9, 1e-15);
  EXPECT_NEAR(CalcKelvinVoigtStepResponse(p, 1e9), 0.9 + 0.05 + 0.02, 1e-15);

  // Piecewise-constant input (ZOH) u_k = sin(k·dt): RK4 with u held per step vs. the exact stepper.
  KelvinVoigtCreepState exact, rk;
  for (int k = 0; k < 5000; ++k) {
    const double u = std::sin(k * dt);
    stepper.Step(u, &exact, nullptr);
    KelvinVoigtCreepState k1, k2, k3, k4, tmp;
    CalcKelvinVoigtCreepDerivative(p, rk, u, &k1);
    for (int i = 0; i < 2; ++i) tmp.x[i] = rk.x[i] + 0.5 * dt * k1.x[i];
    CalcKelvinVoigtCreepDerivative(p, tmp, u, &k2);
    for (int i = 0; i < 2; ++i) tmp.x[i] = rk.x[i] + 0.5 * dt * k2.x[i];
    CalcKelvinVoigtCreepDerivative(p, tmp, u, &k3);
    for (int i = 0; i < 2; ++i) tmp.x[i] = rk.x[i] + dt * k3.x[i];
    CalcKelvinVoigtCreepDerivative(p, tmp, u, &k4);
    for (int i = 0; i < 2; ++i) rk.x[i] += dt / 6 * (k1.x[i] + 2 * k2.x[i] + 2 * k3.x[i] + k4.x[i]);
  }
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(exact.x[i], rk.x[i], 1e-13);
  EXPECT_EQ(stepper.Step(std::numeric_limits<double>::quiet_NaN(), &exact, &y), PiezoStatus::kNonFiniteInput);
}

TEST(PiezoCreepTest, Validation) {
  LogCreepParams p;
  p.creep_factor = 0.5;
  try {
    p.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "log_creep.creep_factor (0.5) must be in [0, 0.1]");
  }
  KelvinVoigtCreepParams chain = TwoElements();
  chain.damping[1] = 0.0;
  EXPECT_THROW(chain.ValidateOrThrow(), common::ValidationError);
  EXPECT_THROW(KelvinVoigtCreepStepper(TwoElements(), 0.0), common::ValidationError);
  KelvinVoigtFitOptions options;
  options.elements_per_decade = 10;  // 41 elements > kMaxCreepElements
  EXPECT_THROW(FitKelvinVoigtCreep(LogCreepParams{}, options), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::actuators
