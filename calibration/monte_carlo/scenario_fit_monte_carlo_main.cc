// The Monte-Carlo study of the `scenario` fit (calibration/scenario_fit_monte_carlo.h), rerunnable:
//   build/calibration/scenario_fit_monte_carlo [--trials 40] [--seed 20261214] [--fixed-grid] [--fit-oversampling M]
//       [--work-dir DIR] [--trials-table]
// Prints per key: true value, bias, Monte-Carlo spread, mean reported σ, their ratio, coverage within 3σ.
// docs/identify.md "scenario" records the numbers of the default run.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "calibration/scenario_fit_monte_carlo.h"

namespace {

int Usage() {
  std::fprintf(stderr,
               "usage: scenario_fit_monte_carlo [--trials N] [--seed S] [--fixed-grid] [--fit-oversampling M] "
               "[--work-dir DIR] [--trials-table]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nanoteleop::calibration;
  int trials = 40;
  unsigned long long seed = 20261214ULL;
  int oversampling = 1;
  bool fixed_grid = false;
  bool trials_table = false;
  std::string work_dir = (std::filesystem::temp_directory_path() /
                          ("nanoteleop-monte-carlo-" + std::to_string(::getpid()))).string();
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--trials" && has_value) {
      trials = std::atoi(argv[++i]);
    } else if (arg == "--seed" && has_value) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (arg == "--fit-oversampling" && has_value) {
      oversampling = std::atoi(argv[++i]);
    } else if (arg == "--work-dir" && has_value) {
      work_dir = argv[++i];
    } else if (arg == "--fixed-grid") {
      fixed_grid = true;
    } else if (arg == "--trials-table") {
      trials_table = true;
    } else {
      return Usage();
    }
  }
  try {
    MonteCarloOptions options = ReferenceMonteCarloOptions(work_dir, trials, seed, oversampling);
    options.random_grid_phase = !fixed_grid;
    const MonteCarloStudy study = RunScenarioFitMonteCarlo(options);
    std::filesystem::remove_all(work_dir);
    if (trials_table) {
      std::printf("trial,grid_phase,converged,flagged,reduced_chi_square,evaluations,wall_time_s");
      for (const auto& key : study.keys) std::printf(",%s,%s_stderr", key.key.c_str(), key.key.c_str());
      std::printf("\n");
      for (std::size_t t = 0; t < study.trials.size(); ++t) {
        const MonteCarloTrial& trial = study.trials[t];
        std::printf("%zu,%.4f,%d,%d,%.4f,%d,%.3f", t, trial.grid_phase, trial.converged ? 1 : 0, trial.flagged ? 1 : 0,
                    trial.reduced_chi_square, trial.evaluations, trial.wall_time_s);
        for (std::size_t j = 0; j < trial.values.size(); ++j) std::printf(",%.9g,%.4g", trial.values[j], trial.stderrs[j]);
        std::printf("\n");
      }
    }
    std::printf("trials %d (grid phase %s, fit oversampling %d, seed %llu): %d unflagged, %d not converged, %.1f s\n",
                trials, fixed_grid ? "fixed" : "random", oversampling, seed, study.unflagged, study.not_converged,
                study.wall_time_s);
    std::printf("%-44s %12s %12s %12s %12s %7s %9s %7s\n", "key", "true", "bias", "MC spread", "mean sigma", "ratio",
                "in 3sigma", "max|z|");
    for (const MonteCarloKeyStats& key : study.keys) {
      std::printf("%-44s %12.5g %12.4g %12.4g %12.4g %7.3f %5d/%-3d %7.2f   (%s)\n", key.key.c_str(), key.true_value,
                  key.bias, key.spread, key.mean_reported_sigma, key.ratio, key.within_3_sigma, trials, key.max_abs_z,
                  key.unit.c_str());
    }
    return 0;
  } catch (const std::exception& error) {
    std::filesystem::remove_all(work_dir);
    std::fprintf(stderr, "scenario_fit_monte_carlo: %s\n", error.what());
    return 1;
  }
}
