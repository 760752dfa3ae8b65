// Simulate → identify tests of identification/fit_indentation.h (issue 6 acceptance).
//
// Monte-Carlo design: each test draws `Trials()` seeded noisy curves from the model itself, fits them, and
// checks (a) the fraction of trials whose estimate lies within 3 reported standard errors of the truth
// (expected 99.73 % for a correct Gaussian stderr; required >= 97 %), and (b) that the mean reported stderr is
// within 20 % of the Monte-Carlo spread (sample std of the estimates). The sample std of T trials has a relative
// standard deviation ≈ 1/√(2T): 5 % at T = 200 (Release), so 20 % is a 4σ band. Debug builds (NDEBUG not
// defined) run 40 trials to keep the suite fast; there 1/√80 = 11 %, so the band is widened to 35 % and the
// coverage requirement to >= 95 % (one miss in 40 trials is still allowed at 97.5 %).

#include "identification/fit_indentation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/random.h"
#include "common/validation.h"
#include "nanophysics/hamaker.h"

namespace nanoteleop::identification {
namespace {

#ifdef NDEBUG
constexpr int kTrials = 200;
constexpr double kSpreadTolerance = 0.20;
constexpr double kCoverage = 0.97;
#else
constexpr int kTrials = 40;
constexpr double kSpreadTolerance = 0.35;
constexpr double kCoverage = 0.95;
#endif

struct Curve {
  std::vector<double> indentation;
  std::vector<double> force;
};

struct Stats {
  std::vector<double> estimates;
  std::vector<double> stderrs;
  double truth = 0.0;
  void Add(double estimate, double stderr_value) {
    estimates.push_back(estimate);
    stderrs.push_back(stderr_value);
  }
  double Coverage() const {
    int inside = 0;
    for (size_t i = 0; i < estimates.size(); ++i) inside += std::abs(estimates[i] - truth) <= 3.0 * stderrs[i];
    return static_cast<double>(inside) / static_cast<double>(estimates.size());
  }
  double Spread() const {
    double mean = 0.0;
    for (double e : estimates) mean += e;
    mean /= static_cast<double>(estimates.size());
    double ss = 0.0;
    for (double e : estimates) ss += (e - mean) * (e - mean);
    return std::sqrt(ss / static_cast<double>(estimates.size() - 1));
  }
  double MeanStderr() const {
    double s = 0.0;
    for (double e : stderrs) s += e;
    return s / static_cast<double>(stderrs.size());
  }
  double Ratio() const { return MeanStderr() / Spread(); }
};

void ExpectCalibrated(const Stats& stats, const char* what) {
  SCOPED_TRACE(what);
  const double coverage = stats.Coverage();
  const double ratio = stats.Ratio();
  ::testing::Test::RecordProperty(std::string(what) + "_coverage", std::to_string(coverage));
  ::testing::Test::RecordProperty(std::string(what) + "_stderr_over_spread", std::to_string(ratio));
  std::printf("  %-28s coverage(3 sigma) = %.3f, mean stderr / MC spread = %.3f (spread %.4g)\n", what, coverage,
              ratio, stats.Spread());
  EXPECT_GE(coverage, kCoverage);
  EXPECT_NEAR(ratio, 1.0, kSpreadTolerance);
}

Curve Simulate(const IndentationFitOptions& truth_options, double modulus, double contact, double baseline,
               double work, double from, double to, int n, double noise, common::RandomGenerator& rng) {
  Curve c;
  const double reduced =
      modulus / (1.0 - truth_options.poisson_ratio * truth_options.poisson_ratio);
  for (int i = 0; i < n; ++i) {
    const double x = from + (to - from) * i / (n - 1);
    const double f = baseline + CalcIndentationForce(truth_options.model, truth_options.geometry, reduced, work,
                                                     x - contact);
    c.indentation.push_back(x);
    c.force.push_back(f + noise * rng.Normal());
  }
  return c;
}

TEST(FitIndentationTest, HertzParaboloidRecoversModulusAndContactPoint) {
  IndentationFitOptions options;
  options.model = IndentationModel::kHertzParaboloid;
  options.geometry.tip_radius = 1e-6;
  options.poisson_ratio = 0.5;
  const double modulus = 5e3, contact = 30e-9, baseline = 0.1e-9, noise = 20e-12;
  common::RandomGenerator root(20240601);
  Stats e_stats{{}, {}, modulus}, c_stats{{}, {}, contact};
  int converged = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    const Curve c = Simulate(options, modulus, contact, baseline, 0.0, -500e-9, 500e-9, 1000, noise, rng);
    const FitResult r = FitIndentation(c.indentation, c.force, options);
    converged += r.converged;
    e_stats.Add(r.Value("youngs_modulus"), r.StdErr("youngs_modulus"));
    c_stats.Add(r.Value("contact_point"), r.StdErr("contact_point"));
    if (trial == 0) {
      EXPECT_EQ(r.num_points, 1000);
      EXPECT_EQ(r.num_free, 3);
      EXPECT_EQ(r.residuals.size(), 1000u);
      EXPECT_EQ(r.correlation.rows(), 3);
      EXPECT_TRUE(r.covariance_ok);
      EXPECT_FALSE(r.rank_deficient);
      EXPECT_NEAR(r.Value("youngs_modulus"), modulus, 0.05 * modulus);
      EXPECT_LE(r.iterations, 15);
    }
  }
  EXPECT_EQ(converged, kTrials);
  ExpectCalibrated(e_stats, "paraboloid E");
  ExpectCalibrated(c_stats, "paraboloid contact point");
}

TEST(FitIndentationTest, HertzConeRecoversModulusAndContactPoint) {
  IndentationFitOptions options;
  options.model = IndentationModel::kHertzCone;
  options.geometry.half_angle = 35.0 * common::kPi / 180.0;
  const double modulus = 20e3, contact = -40e-9, noise = 30e-12;
  common::RandomGenerator root(77);
  Stats e_stats{{}, {}, modulus}, c_stats{{}, {}, contact};
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    const Curve c = Simulate(options, modulus, contact, 0.0, 0.0, -400e-9, 300e-9, 700, noise, rng);
    const FitResult r = FitIndentation(c.indentation, c.force, options);
    ASSERT_TRUE(r.converged) << r.termination;
    e_stats.Add(r.Value("youngs_modulus"), r.StdErr("youngs_modulus"));
    c_stats.Add(r.Value("contact_point"), r.StdErr("contact_point"));
  }
  ExpectCalibrated(e_stats, "cone E");
  ExpectCalibrated(c_stats, "cone contact point");
}

TEST(FitIndentationTest, ThreeSidedPyramidRecoversModulus) {
  IndentationFitOptions options;
  options.model = IndentationModel::kHertzPyramid;
  options.geometry.half_angle = 35.0 * common::kPi / 180.0;
  options.poisson_ratio = 0.3;
  const double modulus = 1e6, contact = 0.0, noise = 0.5e-9;
  common::RandomGenerator root(3);
  Stats e_stats{{}, {}, modulus};
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    const Curve c = Simulate(options, modulus, contact, 0.0, 0.0, -200e-9, 200e-9, 400, noise, rng);
    const FitResult r = FitIndentation(c.indentation, c.force, options);
    ASSERT_TRUE(r.converged) << r.termination;
    e_stats.Add(r.Value("youngs_modulus"), r.StdErr("youngs_modulus"));
  }
  ExpectCalibrated(e_stats, "pyramid E");
}

TEST(FitIndentationTest, FourSidedPyramidAndSneddonSphereRecoverModulus) {
  for (IndentationModel model : {IndentationModel::kHertzPyramid4, IndentationModel::kSneddonSphere}) {
    IndentationFitOptions options;
    options.model = model;
    options.geometry.tip_radius = 200e-9;
    options.geometry.half_angle = 35.0 * common::kPi / 180.0;
    common::RandomGenerator rng(11);
    const Curve c = Simulate(options, 50e3, 10e-9, 0.0, 0.0, -300e-9, 300e-9, 600, 10e-12, rng);
    const FitResult r = FitIndentation(c.indentation, c.force, options);
    ASSERT_TRUE(r.converged) << ToString(model) << ": " << r.termination;
    EXPECT_LE(std::abs(r.Value("youngs_modulus") - 50e3), 4.0 * r.StdErr("youngs_modulus")) << ToString(model);
    EXPECT_LE(std::abs(r.Value("contact_point") - 10e-9), 4.0 * r.StdErr("contact_point")) << ToString(model);
  }
}

TEST(FitIndentationTest, JkrRecoversWorkOfAdhesion) {
  IndentationFitOptions options;
  options.model = IndentationModel::kJkr;
  options.geometry.tip_radius = 1e-6;
  options.baseline = ParameterSetting::Fixed(0.0);
  const double modulus = 50e6, work = 0.05, contact = 5e-9, noise = 1e-9;
  const double reduced = modulus / 0.75;
  const double delta_d = contact::CalcJkrMinimumIndentation(reduced, 1e-6, work);
  common::RandomGenerator root(99);
  Stats w_stats{{}, {}, work}, e_stats{{}, {}, modulus};
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    const Curve c =
        Simulate(options, modulus, contact, 0.0, work, contact + delta_d + 2e-9, contact + 100e-9, 500, noise, rng);
    const FitResult r = FitIndentation(c.indentation, c.force, options);
    ASSERT_TRUE(r.converged) << r.termination;
    w_stats.Add(r.Value("work_of_adhesion"), r.StdErr("work_of_adhesion"));
    e_stats.Add(r.Value("youngs_modulus"), r.StdErr("youngs_modulus"));
  }
  ExpectCalibrated(w_stats, "jkr W");
  ExpectCalibrated(e_stats, "jkr E");
}

TEST(FitIndentationTest, DmtAndMaugisDugdaleSingleCurve) {
  {
    IndentationFitOptions options;
    options.model = IndentationModel::kDmt;
    options.geometry.tip_radius = 50e-9;
    options.baseline = ParameterSetting::Fixed(0.0);
    options.contact_point = ParameterSetting::Fixed(0.0);
    common::RandomGenerator rng(5);
    const Curve c = Simulate(options, 1e9, 0.0, 0.0, 0.05, 0.5e-9, 5e-9, 300, 0.2e-9, rng);
    const FitResult r = FitIndentation(c.indentation, c.force, options);
    ASSERT_TRUE(r.converged) << r.termination;
    EXPECT_LE(std::abs(r.Value("work_of_adhesion") - 0.05), 4.0 * r.StdErr("work_of_adhesion"));
    EXPECT_LE(std::abs(r.Value("youngs_modulus") - 1e9), 4.0 * r.StdErr("youngs_modulus"));
  }
  {
    // Maugis–Dugdale (numeric differentiation): noise-free curve, λ = 1, free E, W, λ.
    IndentationFitOptions options;
    options.model = IndentationModel::kMaugisDugdale;
    options.geometry.tip_radius = 50e-9;
    options.baseline = ParameterSetting::Fixed(0.0);
    options.contact_point = ParameterSetting::Fixed(0.0);
    const double modulus = 1e9, work = 0.05, lambda = 1.0, reduced = modulus / 0.75;
    std::vector<double> x, f;
    for (int i = 0; i < 120; ++i) {
      const double d = 0.2e-9 + 4.8e-9 * i / 119.0;
      x.push_back(d);
      f.push_back(CalcMaugisDugdaleIndentationForce(reduced, 50e-9, work, lambda, d) + 1e-12 * ((i % 7) - 3));
    }
    options.youngs_modulus.value = 0.8e9;
    options.work_of_adhesion.value = 0.04;
    options.maugis_parameter.value = 0.7;
    const FitResult r = FitIndentation(x, f, options);
    ASSERT_TRUE(r.converged) << r.termination;
    EXPECT_NEAR(r.Value("youngs_modulus"), modulus, 1e-3 * modulus);
    EXPECT_NEAR(r.Value("work_of_adhesion"), work, 1e-3 * work);
    EXPECT_NEAR(r.Value("maugis_parameter"), lambda, 1e-2);
  }
}

TEST(FitIndentationTest, RobustLossResistsOutliers) {
  IndentationFitOptions options;
  options.geometry.tip_radius = 1e-6;
  common::RandomGenerator rng(8);
  Curve c = Simulate(options, 5e3, 0.0, 0.0, 0.0, -500e-9, 500e-9, 400, 20e-12, rng);
  const FitResult clean = FitIndentation(c.indentation, c.force, options);
  // 15 one-sided gross outliers (+2 nN = 100σ) in the contact region bias the plain fit.
  for (int i = 250; i < 400; i += 10) c.force[static_cast<size_t>(i)] += 2e-9;
  const FitResult plain = FitIndentation(c.indentation, c.force, options);
  const double e_clean = clean.Value("youngs_modulus");
  const double plain_shift = std::abs(plain.Value("youngs_modulus") - e_clean);
  EXPECT_GT(plain_shift, 5.0 * clean.StdErr("youngs_modulus"));
  for (RobustLoss kind : {RobustLoss::kHuber, RobustLoss::kCauchy, RobustLoss::kSoftL1}) {
    options.loss = {kind, 40e-12};
    const FitResult robust = FitIndentation(c.indentation, c.force, options);
    ASSERT_TRUE(robust.converged) << ToString(kind);
    EXPECT_LT(std::abs(robust.Value("youngs_modulus") - e_clean), 0.2 * plain_shift)
        << ToString(kind) << " clean " << e_clean << " plain " << plain.Value("youngs_modulus") << " robust "
        << robust.Value("youngs_modulus");
  }
}

TEST(FitIndentationTest, KnownNoiseGivesUnitReducedChiSquare) {
  IndentationFitOptions options;
  options.geometry.tip_radius = 1e-6;
  options.noise_stddev = 20e-12;
  common::RandomGenerator rng(21);
  const Curve c = Simulate(options, 5e3, 0.0, 0.0, 0.0, -500e-9, 500e-9, 2000, 20e-12, rng);
  const FitResult r = FitIndentation(c.indentation, c.force, options);
  EXPECT_TRUE(r.noise_known);
  // χ²_red of N − p = 1997 degrees of freedom: 1 ± √(2/1997) = 1 ± 0.032; 4σ band.
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.13);
}

TEST(FitIndentationTest, FixedContactPointAndFixedBaseline) {
  IndentationFitOptions options;
  options.geometry.tip_radius = 1e-6;
  options.contact_point = ParameterSetting::Fixed(0.0);
  options.baseline = ParameterSetting::Fixed(0.0);
  common::RandomGenerator rng(2);
  const Curve c = Simulate(options, 5e3, 0.0, 0.0, 0.0, -100e-9, 500e-9, 300, 20e-12, rng);
  const FitResult r = FitIndentation(c.indentation, c.force, options);
  EXPECT_EQ(r.num_free, 1);
  EXPECT_TRUE(r.Get("contact_point").fixed);
  EXPECT_EQ(r.StdErr("contact_point"), 0.0);
  EXPECT_EQ(r.correlation.rows(), 1);
  EXPECT_LE(std::abs(r.Value("youngs_modulus") - 5e3), 4.0 * r.StdErr("youngs_modulus"));
}

// The elastic fits without a robust loss lump the far baseline and use analytic derivatives (fit_indentation.h).
// Two independent references: the same fit with every point its own residual (lump_far_baseline = false), and the
// autodiff path, reached through a Huber loss whose scale (1 µN = 5e4 σ) no residual comes near — ρ(s) = s there,
// the same least-squares problem. Agreement: the solver stops at relative steps of 1e-10 (SolverSettings), so
// values agree to ~1e-9 relative; stderrs and χ² to 1e-6 (J at solutions that differ by that much).
void ExpectSameFit(const FitResult& a, const FitResult& b, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (size_t i = 0; i < a.parameters.size(); ++i) {
    const FittedParameter& pa = a.parameters[i];
    const FittedParameter& pb = b.parameters[i];
    const double scale = std::max({std::abs(pb.value), pb.stderr_, 1e-30});
    EXPECT_NEAR(pa.value, pb.value, 1e-7 * scale) << pa.name;
    EXPECT_NEAR(pa.stderr_, pb.stderr_, 1e-6 * std::max(pb.stderr_, 1e-30)) << pa.name;
  }
  EXPECT_EQ(a.num_points, b.num_points);
  ASSERT_EQ(a.residuals.size(), b.residuals.size());
  EXPECT_NEAR(a.reduced_chi_square, b.reduced_chi_square, 1e-6 * b.reduced_chi_square);
  for (Eigen::Index i = 0; i < a.correlation.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.correlation.cols(); ++j) EXPECT_NEAR(a.correlation(i, j), b.correlation(i, j), 1e-6);
  }
}

TEST(FitIndentationTest, LumpedAnalyticFitEqualsPointwiseAndAutodiffFits) {
  struct Case {
    IndentationModel model;
    bool baseline_free;
  };
  for (const Case& test_case : {Case{IndentationModel::kHertzParaboloid, true}, Case{IndentationModel::kHertzParaboloid, false},
                                Case{IndentationModel::kHertzCone, true}, Case{IndentationModel::kHertzPyramid4, false},
                                Case{IndentationModel::kSneddonSphere, true}}) {
    IndentationFitOptions options;
    options.model = test_case.model;
    options.geometry.tip_radius = 1e-6;
    if (!test_case.baseline_free) options.baseline = ParameterSetting::Fixed(0.1e-9);
    common::RandomGenerator rng(77);
    // A long approach (3 µm before contact, 300 nm indentation): most points are lumped.
    const Curve c = Simulate(options, 5e3, 30e-9, 0.1e-9, 0.0, -3000e-9, 330e-9, 3000, 20e-12, rng);
    const FitResult lumped = FitIndentation(c.indentation, c.force, options);
    options.lump_far_baseline = false;
    const FitResult pointwise = FitIndentation(c.indentation, c.force, options);
    options.loss = {RobustLoss::kHuber, 1e-6};
    const FitResult autodiff = FitIndentation(c.indentation, c.force, options);
    const std::string what = std::string(ToString(test_case.model)) + (test_case.baseline_free ? " b free" : " b fixed");
    ASSERT_TRUE(lumped.converged && pointwise.converged && autodiff.converged) << what;
    EXPECT_EQ(lumped.num_points, 3000) << what;
    ExpectSameFit(lumped, pointwise, (what + ": lumped vs pointwise").c_str());
    ExpectSameFit(lumped, autodiff, (what + ": analytic vs autodiff").c_str());
    for (size_t i = 0; i < lumped.residuals.size(); ++i) {
      ASSERT_NEAR(lumped.residuals[i], pointwise.residuals[i], 1e-15) << what << " residual " << i;
    }
  }
}

TEST(FitIndentationTest, ContactPointFoundBeforeTheLumpedPointsRepeatsTheFitUnlumped) {
  // The initial contact point is given 150 nm late (true 30 nm), so the lumped region starts at 180 − 0.1·150 =
  // 165 nm, after the true contact: the solver must leave it, and the fit is repeated with every point.
  IndentationFitOptions options;
  options.geometry.tip_radius = 1e-6;
  common::RandomGenerator rng(78);
  const Curve c = Simulate(options, 5e3, 30e-9, 0.0, 0.0, -1000e-9, 330e-9, 2000, 20e-12, rng);
  options.contact_point = ParameterSetting::Free(180e-9);
  const FitResult lumped = FitIndentation(c.indentation, c.force, options);
  options.lump_far_baseline = false;
  const FitResult pointwise = FitIndentation(c.indentation, c.force, options);
  ASSERT_TRUE(lumped.converged);
  EXPECT_LT(lumped.Value("contact_point"), 165e-9);
  EXPECT_NEAR(lumped.Value("contact_point"), 30e-9, 5.0 * lumped.StdErr("contact_point"));
  ExpectSameFit(lumped, pointwise, "late initial contact point");
}

TEST(FitIndentationTest, Refusals) {
  IndentationFitOptions options;
  options.geometry.tip_radius = 1e-6;
  common::RandomGenerator rng(1);
  Curve c = Simulate(options, 5e3, 0.0, 0.0, 0.0, -500e-9, 500e-9, 100, 20e-12, rng);
  {
    Curve bad = c;
    bad.force[10] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(FitIndentation(bad.indentation, bad.force, options), common::ValidationError);
    bad = c;
    bad.indentation[3] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(FitIndentation(bad.indentation, bad.force, options), common::ValidationError);
  }
  {
    const std::vector<double> x(c.indentation.begin(), c.indentation.begin() + 5);
    const std::vector<double> f(c.force.begin(), c.force.begin() + 5);
    EXPECT_THROW(FitIndentation(x, f, options), common::ValidationError);
    const std::vector<double> f_short(c.force.begin(), c.force.begin() + 50);
    EXPECT_THROW(FitIndentation(c.indentation, f_short, options), common::ValidationError);
  }
  {
    // Flat curve: no contact.
    std::vector<double> flat(c.force.size());
    for (size_t i = 0; i < flat.size(); ++i) flat[i] = 20e-12 * rng.Normal();
    EXPECT_THROW(FitIndentation(c.indentation, flat, options), common::ValidationError);
    // Contact point fixed beyond every point: all δ <= 0.
    IndentationFitOptions fixed = options;
    fixed.contact_point = ParameterSetting::Fixed(1e-6);
    try {
      FitIndentation(c.indentation, c.force, fixed);
      ADD_FAILURE() << "no exception";
    } catch (const common::ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find("no contact"), std::string::npos) << e.what();
    }
  }
  {
    IndentationFitOptions bad = options;
    bad.poisson_ratio = 0.7;
    EXPECT_THROW(FitIndentation(c.indentation, c.force, bad), common::ValidationError);
    bad = options;
    bad.loss = {RobustLoss::kCauchy, 0.0};
    EXPECT_THROW(FitIndentation(c.indentation, c.force, bad), common::ValidationError);
  }
  EXPECT_EQ(ParseRobustLoss("soft_l1"), RobustLoss::kSoftL1);
  EXPECT_THAT([] { ParseRobustLoss("l2"); },
              ::testing::ThrowsMessage<common::ValidationError>(
                  ::testing::StrEq("fit.loss (\"l2\") must be one of none, huber, cauchy, soft_l1")));
}

TEST(FitIndentationTest, UnidentifiableParameterIsReported) {
  // Every point is out of contact except a block at one indentation depth: with a free baseline, E and the
  // contact point cannot be separated (the model only sees one δ). Expect the SVD fallback and a flag.
  IndentationFitOptions options;
  options.geometry.tip_radius = 1e-6;
  options.contact_point.value = 0.0;
  std::vector<double> x, f;
  common::RandomGenerator rng(4);
  for (int i = 0; i < 50; ++i) {
    x.push_back(-100e-9 + i * 1e-9);
    f.push_back(20e-12 * rng.Normal());
  }
  for (int i = 0; i < 20; ++i) {
    x.push_back(200e-9);
    f.push_back(CalcHertzParaboloidForce(5e3 / 0.75, 1e-6, 200e-9) + 20e-12 * rng.Normal());
  }
  const FitResult r = FitIndentation(x, f, options);
  EXPECT_TRUE(r.rank_deficient) << r.covariance_method;
  EXPECT_FALSE(r.Get("youngs_modulus").identifiable);
  EXPECT_FALSE(r.Get("contact_point").identifiable);
  EXPECT_TRUE(r.Get("baseline").identifiable);
}

// ----- van der Waals ---------------------------------------------------------------------------------------------

TEST(FitVdwTest, ApproachRecoversHamakerConstant) {
  const double hamaker = 6.5e-20, radius = 20e-9, offset = 0.4e-9, noise = 3e-12;
  VdwApproachFitOptions options;
  options.tip_radius = radius;
  common::RandomGenerator root(6);
  Stats a_stats{{}, {}, hamaker};
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    std::vector<double> s, f;
    for (int i = 0; i < 500; ++i) {
      const double gap = 1.8e-9 + 18.2e-9 * i / 499.0;
      s.push_back(gap + offset);
      f.push_back(-hamaker * radius / (6.0 * gap * gap) + noise * rng.Normal());
    }
    const FitResult r = FitVdwApproach(s, f, options);
    ASSERT_TRUE(r.converged) << r.termination;
    a_stats.Add(r.Value("hamaker_constant"), r.StdErr("hamaker_constant"));
  }
  ExpectCalibrated(a_stats, "vdW approach A");
}

// The baseline fitted jointly with the law (fit_indentation.h): an approach whose deflection signal carries an
// offset and a tilt (virtual deflection), on parameters off the defaults (A = 2.3e-19 J, R = 45 nm, s0 = −1.2 nm,
// b = 4 pN, b1 = 0.3 pN/nm over 2.5–40 nm, 2 pN noise). Calibrated as the other Monte-Carlo tests (file comment);
// the tilt fixed at 0 instead must miss: its bias is far outside the reported errors (the failure the free
// tilt removes; ≥ 3σ on average is the requirement).
TEST(FitVdwTest, JointOffsetAndTiltRecoverHamakerConstant) {
  const double hamaker = 2.3e-19, radius = 45e-9, offset = -1.2e-9, base = 4e-12, tilt = 0.3e-3, noise = 2e-12;
  VdwApproachFitOptions options;
  options.tip_radius = radius;
  options.baseline_slope = ParameterSetting::Free();
  VdwApproachFitOptions untilted = options;
  untilted.baseline_slope = ParameterSetting::Fixed(0.0);
  common::RandomGenerator root(17);
  Stats a_stats{{}, {}, hamaker};
  Stats slope_stats{{}, {}, tilt};
  double untilted_misses = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    std::vector<double> s, f;
    const int n = 400;
    const double s_max = offset + 40e-9;
    for (int i = 0; i < n; ++i) {
      const double gap = 2.5e-9 + 37.5e-9 * i / (n - 1.0);
      s.push_back(gap + offset);
      f.push_back(base + tilt * (gap + offset - s_max) - hamaker * radius / (6.0 * gap * gap) + noise * rng.Normal());
    }
    const FitResult r = FitVdwApproach(s, f, options);
    ASSERT_TRUE(r.converged) << r.termination;
    a_stats.Add(r.Value("hamaker_constant"), r.StdErr("hamaker_constant"));
    slope_stats.Add(r.Value("baseline_slope"), r.StdErr("baseline_slope"));
    const FitResult u = FitVdwApproach(s, f, untilted);
    untilted_misses += std::abs(u.Value("hamaker_constant") - hamaker) / u.StdErr("hamaker_constant") / kTrials;
  }
  ExpectCalibrated(a_stats, "vdW A, joint tilt");
  ExpectCalibrated(slope_stats, "vdW baseline tilt");
  EXPECT_GT(untilted_misses, 3.0);
}

TEST(FitVdwTest, JumpInDeflectionGivesHamaker) {
  // docs/models.md §8: δ_jtc = −d_jtc/2 with d_jtc = (AR/(3k))^{1/3}, so A = 24·k·|δ_jtc|³/R returns A exactly.
  const double hamaker = 6.5e-20, radius = 20e-9, k = 0.1;
  const double d_jtc = nanophysics::CalcJumpToContactGap(hamaker, radius, k);
  const FitResult r = EstimateHamakerFromJumpIn(k, -0.5 * d_jtc, radius, 0.01e-9, 0.01, 1e-9);
  EXPECT_NEAR(r.Value("hamaker_constant"), hamaker, 1e-12 * hamaker);
  const double rel = std::sqrt(std::pow(3.0 * 0.01e-9 / (0.5 * d_jtc), 2) + 0.1 * 0.1 + 0.05 * 0.05);
  EXPECT_NEAR(r.StdErr("hamaker_constant"), rel * hamaker, 1e-9 * hamaker);
  EXPECT_THROW(EstimateHamakerFromJumpIn(k, 0.0, radius, 0.0), common::ValidationError);
  EXPECT_THROW(EstimateHamakerFromJumpIn(-k, 1e-9, radius, 0.0), common::ValidationError);
}

TEST(FitVdwTest, Refusals) {
  VdwApproachFitOptions options;
  std::vector<double> s(20), f(20, 0.0);
  for (int i = 0; i < 20; ++i) s[static_cast<size_t>(i)] = 1e-9 * (i + 2);
  EXPECT_THROW(FitVdwApproach(s, f, options), common::ValidationError);  // no attraction
  f[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FitVdwApproach(s, f, options), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::identification
