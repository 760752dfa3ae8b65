#pragma once
/// Subcommands of the `nanoteleop` program. Each Add*Command registers its options on `app` and returns the
/// subcommand; Run*Command executes it and returns the process exit code. Errors are thrown (the caller turns
/// them into one line on stderr and a non-zero exit).

#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "common/latest_value.h"
#include "config/scenario.h"
#include "live/live_frame.h"
#include "session/session_sample.h"
#include "session/slave_peer.h"

namespace nanoteleop::apps {

/// The house style of every subcommand's --help (docs/conventions.md, "Command line"): a default is written in the
/// option's text as "(default: X)", and the help ends with an "Examples:" block of commands that run as written
/// from the repository root (tests/docs/check_doc_examples.py runs them).
void SetExamples(CLI::App* command, std::initializer_list<const char*> examples);

struct KeysOptions {
  bool markdown = false;
};
CLI::App* AddKeysCommand(CLI::App& app, KeysOptions& options);
int RunKeysCommand(const KeysOptions& options);

struct MaterialsOptions {
  bool markdown = false;
};
CLI::App* AddMaterialsCommand(CLI::App& app, MaterialsOptions& options);
int RunMaterialsCommand(const MaterialsOptions& options);

struct ForcesOptions {
  std::string scenario_path;
  std::vector<std::string> sets;
  std::string gaps;
  std::string from = "0 nm";
  std::string to = "5 nm";
  int points = 51;
  std::string out_path;
  std::string plot_path;
  bool quiet = false;
};
CLI::App* AddForcesCommand(CLI::App& app, ForcesOptions& options);
int RunForcesCommand(const ForcesOptions& options);

struct ForceCurveOptions {
  std::string scenario_path;
  std::vector<std::string> sets;
  std::string model;
  std::string out_path;
  std::string plot_path;
  bool json = false;
  bool quiet = false;
};
CLI::App* AddForceCurveCommand(CLI::App& app, ForceCurveOptions& options);
int RunForceCurveCommand(const ForceCurveOptions& options);

struct AnalyzeOptions {
  std::string scenario_path;
  std::vector<std::string> sets;
  std::string plot_path;
  std::string frequency_response_path;  ///< --frequency-response FILE.csv
  bool json = false;
};
CLI::App* AddAnalyzeCommand(CLI::App& app, AnalyzeOptions& options);
int RunAnalyzeCommand(const AnalyzeOptions& options);

// --- nanoteleop run / replay / sweep (runner/, docs/run.md) ---
struct RunCommandOptions {
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> sets;
  long seed = -1;  ///< -1 = run.seed from the scenario
  bool force = false;
  bool no_plot = false;
  bool quiet = false;
  bool json = false;  ///< print summary.json on stdout
  std::string transport = "in_process";  ///< in_process | dds (the slave in a child process, docs/distributed.md)
  std::string clock = "lockstep";        ///< lockstep | realtime (with --transport dds)
  bool spawn_slave = true;               ///< dds: start `nanoteleop slave` as a child (false: `nanoteleop master`)
};
CLI::App* AddRunCommand(CLI::App& app, RunCommandOptions& options);
/// The options `run` and `master` share: scenario, --out, --set, --seed, --force, --no-plot, --quiet, --json.
void AddRunOptions(CLI::App* command, RunCommandOptions& options);
/// `nanoteleop master SCENARIO`: `run` with the slave in another process found over DDS (started separately).
CLI::App* AddMasterCommand(CLI::App& app, RunCommandOptions& options);

struct SlaveCommandOptions {
  std::string scenario_path;
  std::vector<std::string> sets;
  long seed = -1;
  std::string clock = "lockstep";
  bool quiet = false;
  std::string log_path;  ///< real time: the slave's per-tick CSV
};
/// `nanoteleop slave SCENARIO`: the nano side of a distributed session (distributed/slave_process.h).
CLI::App* AddSlaveCommand(CLI::App& app, SlaveCommandOptions& options);
int RunSlaveCommand(const SlaveCommandOptions& options);
int RunRunCommand(const RunCommandOptions& options);

struct ReplayCommandOptions {
  std::string dir;
  bool quiet = false;
  bool json = false;  ///< the report as one JSON object on stdout
};
CLI::App* AddReplayCommand(CLI::App& app, ReplayCommandOptions& options);
int RunReplayCommand(const ReplayCommandOptions& options);

struct SweepCommandOptions {
  std::string scenario_path;
  std::vector<std::string> varies;
  std::vector<std::string> sets;
  int jobs = 0;
  std::string out_dir;
  bool force = false;
  bool no_plot = false;
  bool quiet = false;
};
CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& options);
int RunSweepCommand(const SweepCommandOptions& options);

// --- nanoteleop view (liveview/, docs/live.md "Browser view") ---
struct ViewServerCommandOptions {
  int port = 8765;
  std::string bind = "127.0.0.1";
};
/// --port and --bind of the commands that serve the browser view.
void AddViewServerOptions(CLI::App* command, ViewServerCommandOptions& options);
}  // namespace nanoteleop::apps
namespace nanoteleop::liveview { struct ViewServerOptions; }
namespace nanoteleop::apps {
/// The options of liveview::ViewServer from the command's.
liveview::ViewServerOptions ToViewServerOptions(const ViewServerCommandOptions& options);

struct ViewCommandOptions {
  std::string dir;
  ViewServerCommandOptions server;
  double duration_s = 0.0;  ///< 0 = until SIGINT
};
CLI::App* AddViewCommand(CLI::App& app, ViewCommandOptions& options);
int RunViewCommand(const ViewCommandOptions& options);

// --- nanoteleop session (live/, docs/live.md) ---
struct SessionCommandOptions {
  std::string scenario_path;         ///< "" = the embedded default as a teleoperation
  std::vector<std::string> sets;
  std::string device = "sim";        ///< apps/session_devices.h
  std::string slave = "inprocess";   ///< inprocess
  double duration_s = 0.0;           ///< 0 = until q or Ctrl-C
  std::string out_dir;               ///< "" = runs/session-<UTC date and time>
  bool force = false;
  bool quiet = false;
  ViewServerCommandOptions view{0, "127.0.0.1"};  ///< the browser view's server (--port 0: a free port)
};
CLI::App* AddSessionCommand(CLI::App& app, SessionCommandOptions& options);
int RunSessionCommand(const SessionCommandOptions& options);

// --- nanoteleop identify (identification/, docs/identify.md) ---
struct IdentifyCommandOptions {
  std::string model;
  std::vector<std::string> data;
  std::string tip_radius;
  std::string half_angle;
  std::string face_angle;
  std::string poisson_ratio;
  std::string baseline = "fixed";
  std::string contact_point;
  std::string contact_threshold;
  std::string fit_range;
  std::string segment;
  std::string spring_constant;
  std::string sensitivity;
  std::vector<std::string> columns;
  std::string loss;
  int jobs = 0;  ///< 0 = hardware threads
  std::string sample_rate;
  std::string temperature;
  int segment_length = 0;  ///< 0 = ThermalFitOptions default
  std::string sader_width;
  std::string sader_length;
  std::string fluid_density;
  std::string fluid_viscosity;
  std::string fit_range_absolute;
  std::string fit_range_force;
  int warmup_samples = 0;
  int play_operators = 16;
  std::string max_threshold;
  std::string step_time;
  std::string reference_time;
  std::string creep_law;  ///< piezo-creep: "" (= log), "log" or "kelvin-voigt"
  std::string tau_min;
  std::string tau_max;
  int elements_per_decade = 0;  ///< 0 = not given (2)
  std::string step_amplitude;
  // model `scenario` (apps/identify_scenario.h)
  std::string scenario_path;
  std::vector<std::string> sets;
  std::vector<std::string> frees;
  std::vector<std::string> matches;
  std::string match_by;
  std::string match_range;
  std::string segment_column = "segment";
  bool no_jump_mask = false;
  std::string fitted_scenario;
  std::string out_path;
  std::string plot_path;
  bool json = false;
  bool quiet = false;
};
CLI::App* AddIdentifyCommand(CLI::App& app, IdentifyCommandOptions& options);
int RunIdentifyCommand(const IdentifyCommandOptions& options);

// --- nanoteleop inspect (identification/readers.h, docs/identify.md "Inspecting a file") ---
struct InspectOptions {
  std::vector<std::string> files;
  bool json = false;
  std::string spring_constant;
  std::string sensitivity;
};
CLI::App* AddInspectCommand(CLI::App& app, InspectOptions& options);
int RunInspectCommand(const InspectOptions& options);

/// Installs a SIGINT handler that only sets the returned flag (run_command.cc).
const std::atomic<bool>* StopOnSigint();
/// The embedded default, then `path` (if not empty), then each --set.
config::Scenario LoadScenarioWithSets(const std::string& path, const std::vector<std::string>& sets);
/// `run` of a loaded scenario (run_command.cc), with the slave of `slave_peer_factory` when not empty.
int RunScenario(const config::Scenario& scenario, const RunCommandOptions& options,
                session::SlavePeerFactory slave_peer_factory, std::optional<std::uint64_t> incarnation = {},
                std::function<void(const session::SessionSample&)> on_sample = {});
/// `run --transport dds` and `master` (distributed_commands.cc).
int RunDistributedMaster(const config::Scenario& scenario, const RunCommandOptions& options);
/// --clock lockstep|realtime.
void AddClockOption(CLI::App* command, std::string& clock);

}  // namespace nanoteleop::apps
