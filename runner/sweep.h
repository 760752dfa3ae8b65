#pragma once
/// Parameter sweeps (nanoteleop sweep, docs/run.md): the Cartesian product of one value list per varied key, each
/// point an independent deterministic RunExperiment in OUT/run_NNNN, run on N std::threads, and a results table
/// OUT/sweep.csv (the varied keys in SI, column names suffixed with their SI unit, then every numeric summary value).

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/scenario.h"

namespace nanoteleop::runner {

struct SweepAxis {
  std::string key;
  std::string column;          ///< "tip.radius_m", "environment.relative_humidity_1"
  std::vector<double> values;  ///< SI
  std::vector<std::string> texts;  ///< each value as the loader reads it ("1e-08 m")
};

/// Parses "key=start:stop:count" or "key=start:stop:count:log" against the schema: start and stop carry the
/// key's unit ("10 nm", "40 %"; a bare number only for dimensionless keys), count >= 1 (count 1 = start only),
/// log spacing needs start and stop of the same sign, non-zero. Throws config::ScenarioError naming `--vary`.
SweepAxis ParseVary(const std::vector<config::KeySpec>& schema, std::string_view spec);

struct SweepOptions {
  std::string out_dir;
  int jobs = 1;
  bool force = false;
  const std::atomic<bool>* stop = nullptr;   ///< no new runs start once set; running ones stop cleanly
  std::function<void(double)> progress;      ///< fraction of runs finished (called from worker threads, serialised)
  std::string scenario_file;
};

struct SweepResult {
  std::vector<std::string> columns;                         ///< header of sweep.csv
  std::vector<std::vector<std::optional<double>>> rows;     ///< one per point, in product order (last axis fastest)
  long failed = 0;                                          ///< runs that threw or whose slave failed
  bool interrupted = false;
  std::vector<std::string> errors;                          ///< one line per failed run
};

/// Runs the sweep and writes OUT/sweep.csv (via .partial + rename). Every point is checked (ValidateExperiment)
/// before anything runs, so a bad point refuses the whole sweep. Throws config::ScenarioError / common::IoError.
SweepResult RunSweep(const config::Scenario& scenario, const std::vector<SweepAxis>& axes,
                     const SweepOptions& options);

}  // namespace nanoteleop::runner
