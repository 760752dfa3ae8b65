#include "calibration/scenario_fit_monte_carlo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "common/error.h"
#include "common/random.h"
#include "runner/run_log.h"
#include "runner/runner.h"

namespace nanoteleop::calibration {
namespace fs = std::filesystem;
namespace {

std::string FormatMeters(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g m", value);
  return buffer;
}

// Trial data: the truth run with the grid shifted by `phase` samples, N(0, σ) on force_N, as Z,F,seg (SI).
std::string WriteTrialData(const MonteCarloOptions& options, double phase, common::RandomGenerator& random,
                           const fs::path& dir) {
  config::Scenario scenario = options.truth;
  const double speed = scenario.GetQuantity("force_curve.speed");
  const auto interval = scenario.GetQuantityOrAuto("force_curve.output_interval");
  // The default output interval is the time for 0.05 nm of travel (assembly/slave_setup.cc).
  const double sample_travel = interval ? *interval * speed : 0.05e-9;
  // The approach's grid is anchored at `start`, the retract's at `end` (the turning point is clamped to it).
  scenario.ApplySet("force_curve.start=" + FormatMeters(scenario.GetQuantity("force_curve.start") + phase * sample_travel));
  scenario.ApplySet("force_curve.end=" + FormatMeters(scenario.GetQuantity("force_curve.end") + phase * sample_travel));
  const runner::RunResult result = runner::RunExperimentInMemory(scenario, {});
  if (!result.ok) throw common::Error("Monte-Carlo truth run failed: " + result.message);
  const runner::RunLog& log = result.log;
  const auto z = log.Numbers("piezo_position_m");
  const auto f = log.Numbers("force_N");
  const auto segment = log.Find("segment");
  if (!z || !f || !segment) {
    throw config::ScenarioError("Monte-Carlo truth: the log needs piezo_position_m, force_N and segment (a force_curve run)");
  }
  const std::string path = (dir / "data.csv").string();
  std::ofstream out(path);
  out << "Z,F,seg\n";
  char line[128];
  for (std::size_t r = 0; r < log.rows(); ++r) {
    std::snprintf(line, sizeof line, "%.12g,%.12g,%d\n", (*z)[r], (*f)[r] + random.Normal(0.0, options.noise_sigma_N),
                  log.Text(*segment, r) == "retract" ? 1 : 0);
    out << line;
  }
  if (!out) throw common::IoError(path + ": write failed");
  return path;
}

}  // namespace

MonteCarloOptions ReferenceMonteCarloOptions(const std::string& work_dir, int trials, std::uint64_t seed,
                                             int fit_oversampling) {
  if (fit_oversampling < 1) throw config::ScenarioError("Monte-Carlo: fit_oversampling must be >= 1");
  MonteCarloOptions options;
  config::Scenario& truth = options.truth;
  truth.ApplySet("experiment.name=monte_carlo_truth");
  truth.ApplySet("interaction.capillary.enabled=false");
  truth.ApplySet("interaction.van_der_waals.hamaker_constant=6.5e-20 J");
  truth.ApplySet("cantilever.stiffness=0.2 N/m");
  truth.ApplySet("force_curve.start=40 nm");
  truth.ApplySet("force_curve.end=-5 nm");
  truth.ApplySet("force_curve.retract_end=55 nm");
  truth.ApplySet("force_curve.output_interval=0.2 ms");  // 0.2 nm at 1 um/s
  options.fit = truth;
  char interval[64];
  std::snprintf(interval, sizeof interval, "force_curve.output_interval=%.17g s", 0.2e-3 / fit_oversampling);
  options.fit.ApplySet(interval);
  // The data's start is raised by up to one sample (the grid phase): the fit's simulation starts one sample
  // higher so that it covers every data point (the free approach there is the same curve).
  options.fit.ApplySet("force_curve.start=40.2 nm");
  options.free.push_back(FreeKey{"interaction.van_der_waals.hamaker_constant", "J", 8e-20, 1e-20, 3e-19});
  options.free.push_back(FreeKey{"cantilever.stiffness", "N/m", 0.17, 0.05, 1.0});
  options.true_values = {6.5e-20, 0.2};
  options.noise_sigma_N = 0.03e-9;
  options.trials = trials;
  options.seed = seed;
  options.work_dir = work_dir;
  return options;
}

MonteCarloStudy RunScenarioFitMonteCarlo(const MonteCarloOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (options.trials < 2) throw config::ScenarioError("Monte-Carlo: trials (" + std::to_string(options.trials) + ") must be >= 2");
  if (options.free.empty() || options.free.size() != options.true_values.size()) {
    throw config::ScenarioError("Monte-Carlo: give one true value per free key");
  }
  if (!(options.noise_sigma_N > 0.0)) throw config::ScenarioError("Monte-Carlo: noise_sigma_N must be > 0");
  if (options.work_dir.empty()) throw config::ScenarioError("Monte-Carlo: work_dir must be given");
  const fs::path dir(options.work_dir);
  fs::create_directories(dir);

  const common::RandomGenerator root(options.seed);
  MonteCarloStudy study;
  for (int t = 0; t < options.trials; ++t) {
    common::RandomGenerator random = root.Split(static_cast<std::uint64_t>(t));
    MonteCarloTrial trial;
    trial.grid_phase = options.random_grid_phase ? random.Uniform() : 0.0;
    ScenarioFitOptions fit;
    fit.data_path = WriteTrialData(options, trial.grid_phase, random, dir);
    fit.free = options.free;
    fit.abscissa = AbscissaSpec{"piezo_position_m", "Z", 1.0};
    fit.segment_column = "seg";
    fit.matches.push_back(MatchSpec{"force_N", "F", "", 1.0, options.noise_sigma_N});
    const ScenarioFitResult result = FitScenario(options.fit, fit);
    for (const FreeKey& key : options.free) {
      const auto& parameter = result.fit.Get(key.key);
      trial.values.push_back(parameter.value);
      trial.stderrs.push_back(parameter.stderr_);
    }
    trial.converged = result.fit.converged;
    trial.flagged = !result.warnings.empty();
    trial.reduced_chi_square = result.fit.reduced_chi_square;
    trial.evaluations = result.evaluations;
    trial.wall_time_s = result.wall_time_s;
    if (!trial.converged) ++study.not_converged;
    if (!trial.flagged) ++study.unflagged;
    study.trials.push_back(std::move(trial));
  }

  for (std::size_t j = 0; j < options.free.size(); ++j) {
    MonteCarloKeyStats stats;
    stats.key = options.free[j].key;
    stats.unit = options.free[j].unit;
    stats.true_value = options.true_values[j];
    double sum = 0.0, sum_sigma = 0.0;
    int n = 0;
    for (const MonteCarloTrial& trial : study.trials) {
      const double z = std::abs(trial.values[j] - stats.true_value) / trial.stderrs[j];
      const bool within = z <= 3.0;  // a zero σ gives z = inf: outside
      if (within) ++stats.within_3_sigma;
      if (trial.flagged) continue;
      if (!within) ++stats.outside_unflagged;
      stats.max_abs_z = std::max(stats.max_abs_z, std::isfinite(z) ? z : std::numeric_limits<double>::infinity());
      sum += trial.values[j];
      sum_sigma += trial.stderrs[j];
      ++n;
    }
    if (n >= 2) {
      stats.mean = sum / n;
      stats.bias = stats.mean - stats.true_value;
      stats.mean_reported_sigma = sum_sigma / n;
      double sq = 0.0;
      for (const MonteCarloTrial& trial : study.trials) {
        if (!trial.flagged) sq += (trial.values[j] - stats.mean) * (trial.values[j] - stats.mean);
      }
      stats.spread = std::sqrt(sq / (n - 1));
      stats.ratio = stats.spread > 0.0 ? stats.mean_reported_sigma / stats.spread : 0.0;
    }
    study.keys.push_back(stats);
  }
  study.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return study;
}

}  // namespace nanoteleop::calibration
