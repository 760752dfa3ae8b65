// The scenario fit's reported standard errors against a seeded Monte-Carlo spread (issue 6: each parameter
// within 3 reported σ over many trials, the reported σ within 20 % of the Monte-Carlo spread). The study is
// calibration/scenario_fit_monte_carlo.h with the grid phase drawn per trial; docs/identify.md "scenario" has
// the 40-trial numbers (build/calibration/scenario_fit_monte_carlo).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "calibration/scenario_fit_monte_carlo.h"

namespace nanoteleop::calibration {
namespace {

namespace fs = std::filesystem;

// 0.6–1.2 s per fit in Release on one core (the last on a loaded machine): 24 trials fit in ~20 s. A Debug build
// (no NDEBUG) is several times slower: 4 trials, with the correspondingly wider band below.
#ifdef NDEBUG
constexpr int kTrials = 24;
#else
constexpr int kTrials = 4;
#endif
constexpr std::uint64_t kSeed = 20261214;

// The band of the ratio mean reported σ / Monte-Carlo spread: the issue's ±20 %, widened to 2.5 sampling σ of
// an SD estimated from n trials, 1/√(2(n − 1)) (Gaussian estimates) — the band a correct σ leaves with
// probability ≈ 1 % for another seed. It still rejects the fixed-grid study (ratio 1.5, docs/identify.md):
// n = 22 unflagged trials: ±0.39; n = 4 (Debug): ±1.0, where only the coverage bites.
double RatioBand(int n) { return std::max(0.2, 2.5 / std::sqrt(2.0 * (n - 1))); }

TEST(ScenarioFitMonteCarloTest, ReportedSigmaMatchesTheSpreadAndCoversTheTruth) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("calibration_monte_carlo_" + std::to_string(::getpid()));
  const MonteCarloStudy study = RunScenarioFitMonteCarlo(ReferenceMonteCarloOptions(dir.string(), kTrials, kSeed));
  fs::remove_all(dir);

  ASSERT_EQ(study.trials.size(), static_cast<std::size_t>(kTrials));
  EXPECT_EQ(study.not_converged, 0);
  // A wrong basin (the start puts the pull-off past the simulated retract, scenario_fit.h rule 3) must be flagged;
  // it is rare (3 of 40 in the documented study): at most a fifth of the trials.
  EXPECT_GE(study.unflagged, kTrials - kTrials / 5);
  ASSERT_GE(study.unflagged, 3);
  const double band = RatioBand(study.unflagged);
  for (const MonteCarloKeyStats& key : study.keys) {
    SCOPED_TRACE(key.key);
    std::printf("%s: bias %.3g, spread %.3g, mean reported sigma %.3g, ratio %.3f (band ±%.2f), %d/%d within 3 sigma\n",
                key.key.c_str(), key.bias, key.spread, key.mean_reported_sigma, key.ratio, band, key.within_3_sigma,
                kTrials);
    // Coverage: every trial the fit does not flag lies within 3 of its reported σ (probability 0.27 % each for a
    // Gaussian estimate, ≈ 6 % over 24 trials for this seed to have one; the jump-position part of the error is
    // uniform, i.e. bounded, which makes the tails thinner).
    EXPECT_EQ(key.outside_unflagged, 0) << "max |z| " << key.max_abs_z;
    EXPECT_GT(key.spread, 0.0);
    EXPECT_NEAR(key.ratio, 1.0, band) << "reported " << key.mean_reported_sigma << ", spread " << key.spread;
    // Unbiased: |bias| within 3 standard errors of the mean, 3·spread/√n.
    EXPECT_LT(std::abs(key.bias), 3.0 * key.spread / std::sqrt(static_cast<double>(study.unflagged)));
  }
  for (const MonteCarloTrial& trial : study.trials) {
    // A flagged trial is a wrong basin, seen in its χ² (≈ 80 measured); an unflagged one fits the noise, χ²_red ≈ 1.
    if (!trial.flagged) {
      EXPECT_LT(trial.reduced_chi_square, 1.3);
    }
  }
}

}  // namespace
}  // namespace nanoteleop::calibration
