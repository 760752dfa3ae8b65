#pragma once
/// Scripted experiments (docs/run.md): one scenario in, one run out — its RunLog (runner/run_log.h: the logged
/// rows as typed columns with units, exact in memory), its numeric results and its summary.json text.
///
/// RunExperiment writes into `out_dir`:
///   log.csv                 the RunLog serialised as the run goes (runner/log_writer.h): one row per logged tick,
///                           columns named with their unit, written in flushed blocks of `logging.block_rows`
///                           complete lines (a killed run leaves a readable prefix);
///   scenario.resolved.yaml  Scenario::ToYaml() with every default filled in and the seed actually used
///                           ("auto" values stay "auto": they resolve to the same numbers again; a comment
///                           after each shows the number it resolved to, runner/derived_values.h);
///   summary.json            the experiment's results plus run metadata (written via .partial + rename).
/// RunExperimentInMemory runs the same experiment without any file or directory (calibration/, `replay`).
/// Plots are drawn by the caller (apps/), which owns the matplotlib scripts.
///
/// Memory: a run keeps every logged row in RunResult::log unless RunOptions::keep_log_rows is false; then only
/// the file has them and the log holds at most one block of `logging.block_rows` rows while running (its
/// columns and row count remain). `nanoteleop run` and `sweep` keep none (their runs may be long and they read
/// nothing back); an in-memory run always keeps them.
///
/// Experiment kinds (`experiment.kind`): force_curve — AFM force spectroscopy on the slave plant.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "config/scenario.h"
#include "runner/run_log.h"
#include "session/session_sample.h"
#include "session/slave_peer.h"

namespace nanoteleop::runner {

struct RunOptions {
  std::string out_dir;                         ///< the run directory (RunExperiment; "" in memory)
  bool keep_log_rows = true;                   ///< false: RunResult::log keeps no rows, only log.csv has them
  std::optional<long> seed;                    ///< overrides run.seed
  bool force = false;                          ///< allow a non-empty out_dir (our files in it are replaced)
  const std::atomic<bool>* stop = nullptr;     ///< checked once per tick; true = stop cleanly (SIGINT)
  std::function<void(double)> progress;        ///< fraction done in [0, 1], called per tick (may be empty)
  std::string scenario_file;                   ///< recorded in summary.json ("" = embedded default)
  /// teleoperation replay input: the operator drive force of every tick (N, x y z in M), as logged; empty = the
  /// operator model drives the handle.
  std::vector<std::array<double, 3>> replay_operator_drive_force;
  /// The slave of the kind's session when it runs elsewhere (distributed/: the master process of `nanoteleop master`
  /// and `run --transport dds`); empty = the in-process slave. Only the kinds of one session (teleoperation,
  /// particle_pushing) take it; the others refuse it. The dds.* and ros2.* keys then count as used.
  session::SlavePeerFactory slave_peer_factory;
  /// The incarnation id of this process's session messages (SessionParams::safety.incarnation); nullopt = the
  /// params' own (1). A distributed master sets its endpoint's, so a restarted master is recognised.
  std::optional<std::uint64_t> session_incarnation;
  /// Called with every tick's sample of a session kind (teleoperation, particle_pushing), e.g. to publish it on
  /// ROS 2 topics (distributed/); may be empty. It runs on the loop's thread: keep it short and allocation-free.
  std::function<void(const session::SessionSample&)> on_sample;
};

/// One numeric summary value; `value` is nullopt for an absent result (e.g. no jump-in on a stiff lever).
struct SummaryValue {
  std::string name;  ///< unit-suffixed, e.g. "pull_off_force_N"
  std::optional<double> value;
};

struct RunResult {
  bool ok = true;            ///< false when the slave model failed (the log keeps every row before)
  bool interrupted = false;  ///< stopped by RunOptions::stop
  std::string message;       ///< failure message
  long rows = 0;             ///< rows logged (log.csv's rows, log.rows())
  RunLog log;                ///< the logged rows (none kept with RunOptions::keep_log_rows = false)
  std::string summary_json;  ///< the text of summary.json (also for an in-memory run, which writes no file)
  std::vector<SummaryValue> summary;  ///< the experiment's numeric results, in summary.json order
  /// Largest tip–sample gap of the run, m (over its ticks or samples); nullopt for an experiment without a
  /// tip–sample interaction (piezo_tracking). RunExperiment turns it into `warnings`.
  std::optional<double> max_gap_m;
  /// Warnings, summary.json `warnings`, printed by `nanoteleop run`: the unused keys (ValidateExperiment), the
  /// kind's own (a session's force feedback beyond the master's sampled bound, assembly::CalcForceFeedbackWarnings)
  /// and the model-validity warnings decided once per run from its gap range (assembly::CalcInteractionWarnings: the
  /// proximity electrostatic law beyond d = R/5).
  std::vector<std::string> warnings;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
};

/// Checks the experiment's cross-field rules and builds its models without running it; throws
/// config::ScenarioError (every model validation error is reported as one, naming the scenario).
///
/// Unused keys (docs/run.md "Keys a run does not use"): every key given a value other than its default (in the file
/// or by --set) must be one the kind reads. A key of another kind's own section (`pushing.*` for a force_curve, see
/// ExperimentKind::own_sections) is an error naming the key and both kinds; any other unused key — shared with
/// other kinds or commands (`tip.radius` for piezo_tracking, `analysis.band_min` for any run) or an option the
/// kind's settings switch off — is listed in the one-line warning returned (RunResult::warnings, summary.json).
/// `distributed`: the slave runs in another process, whose dds.* and ros2.* keys count as used.
std::vector<std::string> ValidateExperiment(const config::Scenario& scenario, bool distributed = false);

/// Runs the scenario's experiment into options.out_dir. Throws config::ScenarioError for a bad scenario and
/// common::IoError for an out_dir that exists and is not empty (unless options.force) or cannot be written.
RunResult RunExperiment(const config::Scenario& scenario, const RunOptions& options);

/// Runs the scenario's experiment in memory only: no file and no directory is created; options.out_dir, force
/// and keep_log_rows are ignored (every row is kept in RunResult::log). Throws config::ScenarioError.
RunResult RunExperimentInMemory(const config::Scenario& scenario, const RunOptions& options);

/// Loads DIR/scenario.resolved.yaml, re-runs it in memory and compares every field of DIR/log.csv with the
/// re-run's field as its RunLog formats it. A teleoperation run logged at every tick is re-simulated from its
/// logged operator input (the operator_drive_force columns drive the handle in place of the operator model);
/// other runs from the scenario. A run whose summary.json is missing or says interrupted is compared over its
/// logged prefix.
struct ReplayReport {
  bool match = false;
  long rows_compared = 0;
  long first_mismatch_row = -1;  ///< 1-based data row (header = row 0); -1 when all match
  std::string column;            ///< column name of the first mismatch
  std::string logged;            ///< the logged text of that field ("<missing>" if the row is absent)
  std::string replayed;
  std::string input;             ///< what drove the re-simulation (the logged operator input, or the scenario)
  std::string message;           ///< one line describing the outcome
};
ReplayReport ReplayExperiment(const std::string& dir, const std::function<void(double)>& progress = {});

/// The run's metadata in summary.json after the kind's values (docs/run.md): warnings, status, interrupted, error,
/// log_rows, seed, wall_time_s, real_time_factor, nanoteleop_version, git_revision, scenario_file.
void AddRunMetadata(const config::Scenario& scenario, const RunResult& run, const RunOptions& options,
                    nlohmann::json& summary);

/// Creates `out_dir` or checks that it is empty (`force`: our files in it are replaced). Throws common::IoError.
void PrepareOutDir(const std::string& out_dir, bool force);

/// Writes `contents` to `path` via `path.partial` + rename. Throws common::IoError.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace nanoteleop::runner
