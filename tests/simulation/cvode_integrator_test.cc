#include "simulation/cvode_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "actuators/cantilever_dynamics.h"
#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::simulation {
namespace {

using common::kPi;

// ẍ + 2ζω·ẋ + ω²x = 0 in SI, state [x, ẋ].
struct Oscillator {
  double omega = 2 * kPi * 13e3;
  double zeta = 0.01;
  double nan_after = std::numeric_limits<double>::infinity();  // t (s) after which the RHS returns NaN
  double fatal_after = std::numeric_limits<double>::infinity();

  static OdeStatus Rhs(void* c, double t, std::span<const double> y, std::span<double> f) noexcept {
    const auto& o = *static_cast<const Oscillator*>(c);
    if (t > o.fatal_after) return OdeStatus::kFatal;
    f[0] = y[1];
    f[1] = -2 * o.zeta * o.omega * y[1] - o.omega * o.omega * y[0];
    if (t > o.nan_after) f[1] = std::nan("");
    return OdeStatus::kOk;
  }
  static OdeStatus Jac(void* c, double, std::span<const double>, std::span<double> j) noexcept {
    const auto& o = *static_cast<const Oscillator*>(c);
    j[0] = 0.0;
    j[1] = 1.0;
    j[2] = -o.omega * o.omega;
    j[3] = -2 * o.zeta * o.omega;
    return OdeStatus::kOk;
  }
  static OdeStatus Roots(void*, double, std::span<const double> y, std::span<double> g) noexcept {
    g[0] = y[0];
    return OdeStatus::kOk;
  }
  OdeSystem System(bool with_roots = false) {
    OdeSystem s;
    s.context = this;
    s.size = 2;
    s.rhs = &Rhs;
    s.jacobian = &Jac;
    if (with_roots) {
      s.num_roots = 1;
      s.roots = &Roots;
    }
    return s;
  }
};

// The time in "CVODE failed at t = <t> s", or NaN.
double FailureTime(const std::string& message) {
  double t = std::nan("");
  if (std::sscanf(message.c_str(), "CVODE failed at t = %lg s", &t) != 1) return std::nan("");
  return t;
}

CvodeOptions Options(double omega, CvodeMethod method, double rtol, double atol_x) {
  CvodeOptions o;
  o.method = method;
  o.relative_tolerance = rtol;
  o.absolute_tolerances = {atol_x, atol_x * omega};
  o.state_scales = {1e-9, 1e-3};
  o.time_scale = 1e-6;
  o.state_names = {"z", "v"};
  return o;
}

struct FreeCase {
  double q;
  CvodeMethod method;
};

class FreeOscillatorTest : public ::testing::TestWithParam<FreeCase> {};

// Free cantilever (Q = 10, 100, 1000) against the closed form of actuators::CalcDampedOscillatorResponse over
// 20 periods. Tolerance origin: CVODE keeps the local error per step below rtol·|y| + atol (WRMS ≤ 1); the flow of
// a damped oscillator does not expand the energy norm (x, v/ω), so local errors at most add up: the global error is
// ≤ N_steps·(rtol·A0 + atol) on the position and ω times that on the velocity. Measured errors are printed.
TEST_P(FreeOscillatorTest, MatchesClosedForm) {
  const FreeCase c = GetParam();
  Oscillator osc;
  osc.zeta = 1.0 / (2.0 * c.q);
  const double rtol = 1e-8, atol = 1e-14;
  CvodeIntegrator integrator(osc.System(), Options(osc.omega, c.method, rtol, atol));
  const double x0 = 5e-9, v0 = 0.0;
  std::vector<double> y = {x0, v0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  const double period = 2 * kPi / osc.omega;
  double max_error = 0.0, max_velocity_error = 0.0;
  for (int i = 1; i <= 200; ++i) {
    const double t_out = i * period / 10.0;
    double t = 0.0;
    ASSERT_EQ(integrator.Advance(t_out, false, y, &t), IntegratorStatus::kOk) << integrator.summary().message();
    ASSERT_DOUBLE_EQ(t, t_out);
    const actuators::OscillatorResponse exact =
        actuators::CalcDampedOscillatorResponse(osc.omega, osc.zeta, x0, v0, 0.0, t);
    max_error = std::max(max_error, std::abs(y[0] - exact.position));
    max_velocity_error = std::max(max_velocity_error, std::abs(y[1] - exact.velocity));
  }
  const IntegratorSummary& s = integrator.summary();
  const double bound = static_cast<double>(s.num_steps) * (rtol * x0 + atol);
  EXPECT_LT(max_error, bound);
  EXPECT_LT(max_velocity_error, bound * osc.omega);
  std::printf("Q = %g %s: max |Δz| = %.3g m (bound %.3g), max |Δv| = %.3g m/s, steps %ld, rhs %ld, jac %ld, "
              "etf %ld\n",
              c.q, c.method == CvodeMethod::kBdf ? "BDF" : "Adams", max_error, bound, max_velocity_error,
              s.num_steps, s.num_rhs_evals, s.num_jac_evals, s.num_error_test_failures);
  EXPECT_GT(s.num_steps, 0);
  EXPECT_GT(s.num_rhs_evals, s.num_steps);
  EXPECT_GT(s.last_step_size, 0.0);
}

INSTANTIATE_TEST_SUITE_P(QualityFactors, FreeOscillatorTest,
                         ::testing::Values(FreeCase{10, CvodeMethod::kBdf}, FreeCase{100, CvodeMethod::kBdf},
                                           FreeCase{1000, CvodeMethod::kBdf}, FreeCase{10, CvodeMethod::kAdams},
                                           FreeCase{100, CvodeMethod::kAdams}, FreeCase{1000, CvodeMethod::kAdams}));

// Undamped x0 cos ωt crosses zero at t = π/(2ω). The root finder itself is exact to ~100·ε·t; the root time error is
// the solution's position error over |v| = x0·ω, i.e. ≤ N_steps·(rtol·x0 + atol)/(x0·ω) as in the test above.
TEST(CvodeIntegratorTest, FindsRootsAndInterpolates) {
  Oscillator osc;
  osc.zeta = 0.0;
  CvodeIntegrator integrator(osc.System(true), Options(osc.omega, CvodeMethod::kBdf, 1e-10, 1e-16));
  std::vector<double> y = {1e-9, 0.0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  double t = 0.0;
  ASSERT_EQ(integrator.Advance(1.0 / 13e3, true, y, &t), IntegratorStatus::kRootFound);
  const auto root_tolerance = [&] {
    return static_cast<double>(integrator.summary().num_steps) * (1e-10 * 1e-9 + 1e-16) / (1e-9 * osc.omega);
  };
  EXPECT_NEAR(t, kPi / (2 * osc.omega), root_tolerance());
  std::vector<int> roots(1);
  integrator.RootsFound(roots);
  EXPECT_EQ(roots[0], -1);
  // Dense output inside the last step, and its derivative.
  std::vector<double> dense(2);
  ASSERT_EQ(integrator.Interpolate(t, 0, dense), IntegratorStatus::kOk);
  EXPECT_NEAR(dense[0], 0.0, 1e-18);
  ASSERT_EQ(integrator.Interpolate(t, 1, dense), IntegratorStatus::kOk);
  EXPECT_NEAR(dense[0], -1e-9 * osc.omega, 1e-6 * 1e-9 * osc.omega);
  // Continue to the stop time: the next root (at 3π/(2ω)) lies beyond it.
  ASSERT_EQ(integrator.Advance(1.0 / 13e3 * 0.5, true, y, &t), IntegratorStatus::kOk);
  EXPECT_DOUBLE_EQ(t, 0.5 / 13e3);
  // Restart, with counters accumulating.
  const long steps = integrator.summary().num_steps;
  ASSERT_EQ(integrator.Reinitialize(t, y), IntegratorStatus::kOk);
  EXPECT_EQ(integrator.summary().num_steps, steps);
  EXPECT_EQ(integrator.summary().num_reinitializations, 2);
  ASSERT_EQ(integrator.Advance(1.0 / 13e3, true, y, &t), IntegratorStatus::kRootFound);
  EXPECT_NEAR(t, 3 * kPi / (2 * osc.omega), root_tolerance());
  integrator.RootsFound(roots);
  EXPECT_EQ(roots[0], 1);
  EXPECT_GT(integrator.summary().num_steps, steps);
}

// With root_directions = {+1} only the upward zero crossing of x0 cos ωt (at 3π/(2ω)) stops the integrator; the
// downward one at π/(2ω) passes. Root tolerance as in the test above.
TEST(CvodeIntegratorTest, RootDirectionFiltersCrossings) {
  Oscillator osc;
  osc.zeta = 0.0;
  CvodeOptions options = Options(osc.omega, CvodeMethod::kBdf, 1e-10, 1e-16);
  options.root_directions = {1};
  CvodeIntegrator integrator(osc.System(true), options);
  std::vector<double> y = {1e-9, 0.0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  double t = 0.0;
  ASSERT_EQ(integrator.Advance(1.0 / 13e3, true, y, &t), IntegratorStatus::kRootFound);
  const double tolerance =
      static_cast<double>(integrator.summary().num_steps) * (1e-10 * 1e-9 + 1e-16) / (1e-9 * osc.omega);
  EXPECT_NEAR(t, 3 * kPi / (2 * osc.omega), tolerance);
  std::vector<int> roots(1);
  integrator.RootsFound(roots);
  EXPECT_EQ(roots[0], 1);
  options.root_directions = {2};
  EXPECT_THROW(CvodeIntegrator(osc.System(true), options), common::ValidationError);
  options.root_directions = {1, 1};
  EXPECT_THROW(CvodeIntegrator(osc.System(true), options), common::ValidationError);
}

// A NaN from the right-hand side is reported with the time, the state and CVODE's flag name.
TEST(CvodeIntegratorTest, NanFromRhsIsReportedNotHidden) {
  Oscillator osc;
  osc.nan_after = 2e-5;
  CvodeIntegrator integrator(osc.System(), Options(osc.omega, CvodeMethod::kBdf, 1e-8, 1e-14));
  std::vector<double> y = {1e-9, 0.0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  double t = 0.0;
  EXPECT_EQ(integrator.Advance(1e-4, false, y, &t), IntegratorStatus::kFailure);
  const std::string message(integrator.summary().message());
  std::printf("%s\n", message.c_str());
  EXPECT_LE(FailureTime(message), 2e-5) << message;  // the last successful step, just before the NaN
  EXPECT_GT(FailureTime(message), 1e-5) << message;
  EXPECT_NE(message.find("CV_RHSFUNC_FAIL"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
  EXPECT_NE(message.find("state [z = "), std::string::npos) << message;
  EXPECT_NE(message.find(", v = "), std::string::npos) << message;
  EXPECT_EQ(integrator.summary().status, IntegratorStatus::kFailure);
  EXPECT_LT(integrator.summary().flag, 0);
}

TEST(CvodeIntegratorTest, FatalStatusStopsIntegration) {
  Oscillator osc;
  osc.fatal_after = 1e-5;
  CvodeIntegrator integrator(osc.System(), Options(osc.omega, CvodeMethod::kAdams, 1e-8, 1e-14));
  std::vector<double> y = {1e-9, 0.0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  double t = 0.0;
  EXPECT_EQ(integrator.Advance(1e-4, false, y, &t), IntegratorStatus::kFailure);
  const std::string message(integrator.summary().message());
  EXPECT_NE(message.find("CV_RHSFUNC_FAIL"), std::string::npos) << message;
  EXPECT_LE(FailureTime(message), 1e-5) << message;
  EXPECT_GT(FailureTime(message), 5e-6) << message;
}

TEST(CvodeIntegratorTest, MaxStepsIsReported) {
  Oscillator osc;
  CvodeOptions options = Options(osc.omega, CvodeMethod::kBdf, 1e-8, 1e-14);
  options.max_num_steps = 10;
  CvodeIntegrator integrator(osc.System(), options);
  std::vector<double> y = {1e-9, 0.0};
  ASSERT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
  double t = 0.0;
  EXPECT_EQ(integrator.Advance(1e-3, false, y, &t), IntegratorStatus::kFailure);
  const std::string message(integrator.summary().message());
  std::printf("%s\n", message.c_str());
  EXPECT_NE(message.find("CV_TOO_MUCH_WORK"), std::string::npos) << message;
  EXPECT_NE(message.find("state [z = "), std::string::npos) << message;
  EXPECT_EQ(integrator.summary().num_steps, 10);
}

// The scaling is internal: other scales give the same trajectory to the tolerance (rtol·A0 + atol, ×20 periods).
TEST(CvodeIntegratorTest, ScalesDoNotChangeTheAnswer) {
  Oscillator osc;
  auto run = [&](std::vector<double> scales, double time_scale) {
    CvodeOptions o = Options(osc.omega, CvodeMethod::kBdf, 1e-9, 1e-15);
    o.state_scales = scales;
    o.time_scale = time_scale;
    CvodeIntegrator integrator(osc.System(), o);
    std::vector<double> y = {5e-9, 0.0};
    EXPECT_EQ(integrator.Reinitialize(0.0, y), IntegratorStatus::kOk);
    double t = 0.0;
    EXPECT_EQ(integrator.Advance(20 / 13e3, false, y, &t), IntegratorStatus::kOk);
    return y[0];
  };
  EXPECT_NEAR(run({1e-9, 1e-3}, 1e-6), run({1.0, 1.0}, 1.0), 20 * 10 * (1e-9 * 5e-9 + 1e-15));
}

TEST(CvodeIntegratorTest, OptionsAreValidated) {
  Oscillator osc;
  CvodeOptions o = Options(osc.omega, CvodeMethod::kBdf, 0.0, 1e-14);
  EXPECT_THROW(CvodeIntegrator(osc.System(), o), common::ValidationError);
  o = Options(osc.omega, CvodeMethod::kBdf, 1e-8, 1e-14);
  o.absolute_tolerances.pop_back();
  EXPECT_THROW(CvodeIntegrator(osc.System(), o), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::simulation
