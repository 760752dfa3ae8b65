// Simulate → identify tests of identification/piezo_fit.h. Monte-Carlo acceptance as in
// fit_indentation_test.cc (coverage >= 97 % within 3σ, mean stderr within 20 % of the MC spread, Release;
// Debug runs fewer trials with wider bands).
#include "identification/piezo_fit.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/identification/monte_carlo_stats.h"

#include "actuators/piezo_creep.h"

#include "common/physical_constants.h"
#include "common/random.h"
#include "common/validation.h"

namespace nanoteleop::identification {
namespace {

using testing::kCoverage;
using testing::kSpreadTolerance;
using testing::kTrials;

using Stats = testing::MonteCarloStats;

void ExpectCalibrated(const Stats& s, const char* what) {
  testing::ExpectCalibrated(s, what, kCoverage, kSpreadTolerance);
}

/// Two periods of the V14 (docs/models.md §11) raised-cosine input 0–100 V, `per_period` samples each.
std::vector<double> RaisedCosine(int periods, int per_period, double amplitude) {
  std::vector<double> u;
  for (int i = 0; i <= periods * per_period; ++i) {
    u.push_back(0.5 * amplitude * (1.0 - std::cos(2.0 * common::kPi * i / per_period)));
  }
  return u;
}

TEST(PiezoFitTest, BoucWenRecoversParameters) {
  const actuators::BoucWenParams truth;  // V14: d_p 0.1 µm/V, A 0.3, B 0.02, Γ 0.01
  const std::vector<double> u = RaisedCosine(2, 300, 100.0);
  const double noise = 10e-9;
  std::vector<double> clean(u.size());
  actuators::BoucWenState state{0.0, u[0]};
  for (size_t i = 0; i < u.size(); ++i) actuators::UpdateBoucWen(truth, u[i], &state, &clean[i]);
  Stats dp{{}, {}, truth.piezo_gain}, a{{}, {}, truth.a}, b{{}, {}, truth.b}, g{{}, {}, truth.gamma};
  common::RandomGenerator root(55);
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    std::vector<double> x = clean;
    for (double& v : x) v += noise * rng.Normal();
    const FitResult r = FitBoucWen(u, x, BoucWenFitOptions{});
    ASSERT_TRUE(r.converged) << r.termination;
    dp.est.push_back(r.Value("piezo_gain"));
    dp.err.push_back(r.StdErr("piezo_gain"));
    a.est.push_back(r.Value("a"));
    a.err.push_back(r.StdErr("a"));
    b.est.push_back(r.Value("b"));
    b.err.push_back(r.StdErr("b"));
    g.est.push_back(r.Value("gamma"));
    g.err.push_back(r.StdErr("gamma"));
    if (trial == 0) {
      EXPECT_EQ(r.Value("dissipative"), 1.0);
      std::printf("%s", r.Format().c_str());
    }
  }
  ExpectCalibrated(dp, "bouc-wen d_p");
  ExpectCalibrated(a, "bouc-wen A");
  ExpectCalibrated(b, "bouc-wen B");
  ExpectCalibrated(g, "bouc-wen Gamma");
}

TEST(PiezoFitTest, BoucWenRefusals) {
  const std::vector<double> u = RaisedCosine(1, 50, 100.0);
  std::vector<double> x(u.size(), 0.0);
  for (size_t i = 0; i < u.size(); ++i) x[i] = 1e-7 * u[i];
  std::vector<double> bad = x;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FitBoucWen(u, bad, {}), common::ValidationError);
  EXPECT_THROW(FitBoucWen(std::vector<double>(u.begin(), u.begin() + 10), std::vector<double>(x.begin(), x.begin() + 10),
                          {}),
               common::ValidationError);
  EXPECT_THROW(FitBoucWen(std::vector<double>(u.size(), 5.0), x, {}), common::ValidationError);
}

TEST(PiezoFitTest, PrandtlIshlinskiiWeightsAndStderr) {
  // Data from a Bouc–Wen loop (the PI model is then an approximation): the fit must match the loop to the
  // noise-free PI residual and give finite stderrs for the positive weights.
  const actuators::BoucWenParams bw;
  const std::vector<double> u = RaisedCosine(3, 200, 100.0);
  std::vector<double> x(u.size());
  actuators::BoucWenState state{0.0, u[0]};
  common::RandomGenerator rng(7);
  for (size_t i = 0; i < u.size(); ++i) {
    actuators::UpdateBoucWen(bw, u[i], &state, &x[i]);
    x[i] += 5e-9 * rng.Normal();
  }
  actuators::PrandtlIshlinskiiFitOptions options;
  options.operator_count = 8;
  const PrandtlIshlinskiiIdentification id = FitPrandtlIshlinskiiLog(u, x, options);
  EXPECT_EQ(id.params.operator_count, 8);
  EXPECT_GT(id.result.Value("linear_weight"), 0.0);
  EXPECT_GT(id.result.StdErr("linear_weight"), 0.0);
  double rms = 0.0;
  for (double r : id.result.residuals) rms += r * r;
  rms = std::sqrt(rms / static_cast<double>(id.result.residuals.size()));
  EXPECT_LT(rms, 0.02 * 8e-6);  // within 2 % of the 8 µm stroke
  for (int j = 0; j < 8; ++j) {
    const FittedParameter& w = id.result.Get("weight_" + std::to_string(j));
    if (!w.fixed) {
      EXPECT_GT(w.stderr_, 0.0);
    }
  }
}

TEST(PiezoFitTest, PrandtlIshlinskiiExactModelMonteCarlo) {
  // Data from a PI model with the fit's own thresholds: the linear estimator is unbiased, so the coverage and
  // stderr tests apply to p0.
  actuators::PrandtlIshlinskiiParams truth;
  truth.linear_weight = 0.05e-6;
  truth.operator_count = 4;
  for (int j = 0; j < 4; ++j) {
    truth.thresholds[static_cast<size_t>(j)] = 25.0 * (j + 1);
    truth.weights[static_cast<size_t>(j)] = 0.02e-6 * (4 - j);
  }
  const std::vector<double> u = RaisedCosine(2, 200, 100.0);
  std::vector<double> clean(u.size());
  actuators::PrandtlIshlinskiiState state;
  for (size_t i = 0; i < u.size(); ++i) actuators::UpdatePrandtlIshlinskii(truth, u[i], &state, &clean[i]);
  actuators::PrandtlIshlinskiiFitOptions options;
  options.operator_count = 4;
  options.max_threshold = 100.0;
  Stats p0{{}, {}, truth.linear_weight};
  common::RandomGenerator root(8);
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    std::vector<double> x = clean;
    for (double& v : x) v += 5e-9 * rng.Normal();
    const PrandtlIshlinskiiIdentification id = FitPrandtlIshlinskiiLog(u, x, options);
    p0.est.push_back(id.result.Value("linear_weight"));
    p0.err.push_back(id.result.StdErr("linear_weight"));
  }
  ExpectCalibrated(p0, "PI p0");
}

TEST(PiezoFitTest, LogCreepRecoversCreepFactor) {
  const double amplitude = 1e-6, gamma = 0.015, noise = 1e-9;
  std::vector<double> t;
  for (int i = 0; i < 200; ++i) t.push_back(0.1 * std::pow(10.0, 4.0 * i / 199.0));
  Stats g{{}, {}, gamma};
  common::RandomGenerator root(10);
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    std::vector<double> x;
    for (double ti : t) x.push_back(amplitude * (1.0 + gamma * std::log10(ti / 0.1)) + noise * rng.Normal());
    const FitResult r = FitLogCreep(t, x);
    g.est.push_back(r.Value("creep_factor"));
    g.err.push_back(r.StdErr("creep_factor"));
  }
  ExpectCalibrated(g, "log creep gamma");
  EXPECT_THROW(FitLogCreep(std::vector<double>{0.01, 0.02}, std::vector<double>{1.0, 1.0}), common::ValidationError);
}

TEST(PiezoFitTest, KelvinVoigtChainFollowsLogCreepStep) {
  // A measured step response following the log law (γ = 0.015) is fitted by the KV chain to well below 0.1 % of
  // the step over 0.1–1000 s (the same approximation quality actuators::FitKelvinVoigtCreep reaches on the law).
  const actuators::LogCreepParams law;
  std::vector<double> t, x;
  for (int i = 0; i < 300; ++i) {
    const double ti = 0.1 * std::pow(10.0, 4.0 * i / 299.0);
    t.push_back(ti);
    x.push_back(2e-6 * actuators::CalcLogCreepFactor(law, ti));
  }
  KelvinVoigtStepFitOptions options;
  options.step_amplitude = 2e-6;
  const KelvinVoigtIdentification id = FitKelvinVoigtStepResponse(t, x, options);
  EXPECT_GT(id.params.element_count, 0);
  EXPECT_NO_THROW(id.params.ValidateOrThrow());
  for (size_t i = 0; i < t.size(); i += 10) {
    EXPECT_NEAR(2e-6 * actuators::CalcKelvinVoigtStepResponse(id.params, t[i]), x[i], 1e-3 * 2e-6) << t[i];
  }
}

// A Kelvin–Voigt chain on the fit's own τ grid (0.1, 1, 10, 100 s): the step response simulated with the
// actuators' exact ZOH stepper (an independent algorithm from the fit's closed-form columns) for a 5 µm length
// step at t = 0 from a 1 µm level, logged every 50 ms for 200 s with 2 nm noise. Every compliance is far from its
// bound (≥ 100 nm of creep against stderrs of a few nm), so the NNLS active set is the full set in every trial and
// the linear covariance is exact: the Monte-Carlo acceptance of the file comment applies to g0 and each C_i.
TEST(PiezoFitTest, KelvinVoigtStepResponseRecoversChainMonteCarlo) {
  const double step = 5e-6, level = 1e-6, noise = 2e-9, dt = 0.05;
  actuators::KelvinVoigtCreepParams truth;
  truth.instantaneous_gain = 0.9;
  truth.element_count = 4;
  const double compliance[4] = {0.03, 0.02, 0.02, 0.03};
  for (int i = 0; i < 4; ++i) {
    const double tau = 0.1 * std::pow(10.0, i);
    truth.stiffness[static_cast<size_t>(i)] = 1.0 / compliance[i];
    truth.damping[static_cast<size_t>(i)] = tau / compliance[i];
  }
  const actuators::KelvinVoigtCreepStepper stepper(truth, dt);
  std::vector<double> t, clean;
  actuators::KelvinVoigtCreepState state;
  t.push_back(0.0);
  clean.push_back(level + actuators::CalcKelvinVoigtCreepOutput(truth, state, step));
  for (int k = 1; k <= 4000; ++k) {
    double y = 0.0;
    ASSERT_EQ(stepper.Step(step, &state, &y), actuators::PiezoStatus::kOk);
    t.push_back(k * dt);
    clean.push_back(level + y);
  }
  KelvinVoigtStepFitOptions options;
  options.step_amplitude = step;
  options.offset = level;
  options.min_time_constant = 0.1;
  options.max_time_constant = 100.0;
  options.elements_per_decade = 1;
  ASSERT_EQ(options.ElementCount(), 4);
  Stats g0{{}, {}, truth.instantaneous_gain};
  std::vector<Stats> c;
  for (double v : compliance) c.push_back(Stats{{}, {}, v});
  common::RandomGenerator root(61);
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    std::vector<double> x = clean;
    for (double& v : x) v += noise * rng.Normal();
    const KelvinVoigtIdentification id = FitKelvinVoigtStepResponse(t, x, options);
    ASSERT_TRUE(id.result.converged) << id.result.termination;
    ASSERT_EQ(id.params.element_count, 4) << "an element reached its bound; the test's premise fails";
    g0.est.push_back(id.result.Value("instantaneous_gain"));
    g0.err.push_back(id.result.StdErr("instantaneous_gain"));
    for (int i = 0; i < 4; ++i) {
      const std::string name = "compliance_" + std::to_string(i);
      c[static_cast<size_t>(i)].est.push_back(id.result.Value(name));
      c[static_cast<size_t>(i)].err.push_back(id.result.StdErr(name));
    }
    if (trial == 0) {
      std::printf("%s", id.result.Format().c_str());
      EXPECT_EQ(id.result.num_free, 5);
      EXPECT_EQ(id.result.num_points, 4001);
      EXPECT_EQ(id.result.Value("time_constant_2"), 10.0);
      EXPECT_TRUE(id.result.Get("offset").fixed);
    }
  }
  ExpectCalibrated(g0, "kelvin-voigt g0");
  for (int i = 0; i < 4; ++i) ExpectCalibrated(c[static_cast<size_t>(i)], ("kelvin-voigt C_" + std::to_string(i)).c_str());
}

// An element the data do not need sits at its bound 0: reported fixed with stderr 0 and no correlation row, and
// the chain handed to actuators drops it.
TEST(PiezoFitTest, KelvinVoigtElementAtBoundHasNoStderr) {
  actuators::KelvinVoigtCreepParams truth;
  truth.instantaneous_gain = 1.0;
  truth.element_count = 1;
  truth.stiffness[0] = 1.0 / 0.05;
  truth.damping[0] = 1.0 / 0.05;  // τ = 1 s
  std::vector<double> t, x;
  common::RandomGenerator rng(62);
  for (int k = 0; k <= 2000; ++k) {
    t.push_back(0.01 * k);
    x.push_back(actuators::CalcKelvinVoigtStepResponse(truth, t.back()) + 1e-4 * rng.Normal());
  }
  KelvinVoigtStepFitOptions options;
  options.min_time_constant = 1.0;
  options.max_time_constant = 1000.0;  // 1, 10, 100, 1000 s: only τ = 1 s is in the data
  options.elements_per_decade = 1;
  const KelvinVoigtIdentification id = FitKelvinVoigtStepResponse(t, x, options);
  int at_bound = 0;
  for (int i = 0; i < 4; ++i) {
    const FittedParameter& p = id.result.Get("compliance_" + std::to_string(i));
    if (p.at_bound) {
      ++at_bound;
      EXPECT_TRUE(p.fixed);
      EXPECT_EQ(p.value, 0.0);
      EXPECT_EQ(p.stderr_, 0.0);
    } else {
      EXPECT_GT(p.stderr_, 0.0);
    }
  }
  EXPECT_GE(at_bound, 1);
  EXPECT_EQ(id.params.element_count, 4 - at_bound);
  EXPECT_EQ(id.result.correlation.rows(), id.result.num_free);
  // τ = 1 s carries the creep: 0.05 to 3 of its stderr.
  EXPECT_NEAR(id.result.Value("compliance_0"), 0.05, 3.0 * id.result.StdErr("compliance_0"));
}

TEST(PiezoFitTest, KelvinVoigtRefusals) {
  std::vector<double> t, x;
  for (int k = 0; k < 5; ++k) {
    t.push_back(k);
    x.push_back(1.0);
  }
  KelvinVoigtStepFitOptions options;
  options.min_time_constant = 1.0;
  options.max_time_constant = 100.0;  // 5 elements need > 6 samples
  EXPECT_THROW(FitKelvinVoigtStepResponse(t, x, options), common::ValidationError);
  KelvinVoigtStepFitOptions reversed;
  reversed.min_time_constant = 10.0;
  reversed.max_time_constant = 1.0;
  EXPECT_THROW(reversed.ValidateOrThrow(), common::ValidationError);
  KelvinVoigtStepFitOptions too_many;
  too_many.min_time_constant = 1e-6;
  too_many.max_time_constant = 1e6;  // 12 decades × 2 + 1 = 25 > 24
  EXPECT_EQ(too_many.ElementCount(), 25);
  EXPECT_THROW(too_many.ValidateOrThrow(), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::identification
