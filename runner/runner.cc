#include "runner/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "assembly/interaction_setup.h"
#include "common/error.h"
#include "common/quantity.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "runner/derived_values.h"
#include "runner/experiment_kinds.h"
#include "runner/log_writer.h"

namespace nanoteleop::runner {
namespace fs = std::filesystem;
namespace {

// The files a run or a live session (live/live_session.h: its operator input and events too) writes.
const char* const kOurFiles[] = {"log.csv",          "log.csv.partial",        "summary.json",
                                 "summary.json.partial", "scenario.resolved.yaml", "scenario.resolved.yaml.partial",
                                 "operator_input.csv", "events.csv"};

}  // namespace

void PrepareOutDir(const std::string& dir, bool force) {
  if (dir.empty()) throw common::ValidationError("no output directory given");
  std::error_code error;
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error)) throw common::IoError(dir + ": exists and is not a directory");
    if (!fs::is_empty(dir, error)) {
      if (!force) {
        throw common::IoError(dir + ": exists and is not empty; nothing was written (choose another --out, or "
                                       "--force to replace the run in it)");
      }
      for (const char* name : kOurFiles) fs::remove(fs::path(dir) / name, error);
      for (const ExperimentKind& kind : ExperimentKinds()) fs::remove(fs::path(dir) / kind.plot_file, error);
    }
  } else {
    fs::create_directories(dir, error);
    if (error) throw common::IoError(dir + ": cannot create the output directory: " + error.message());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw common::IoError(partial + ": cannot open for writing");
    out << contents;
    out.close();
    if (!out) throw common::IoError(partial + ": write failed");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) throw common::IoError(path + ": cannot move into place");
}

namespace {

const ExperimentKind* OwnerOfKey(std::string_view key) {
  for (const ExperimentKind& kind : ExperimentKinds()) {
    for (const std::string_view section : kind.own_sections) {
      if (key.substr(0, section.size()) == section) return &kind;
    }
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> ValidateExperiment(const config::Scenario& scenario, bool distributed) {
  scenario.ForgetReads();
  const ExperimentKind& kind = FindExperimentKind(scenario);
  kind.validate(scenario);
  DerivedValueNotes notes;
  kind.describe_derived_values(scenario, notes);
  // The runner's own: the summary's name and seed.
  scenario.GetText("experiment.name");
  scenario.GetInteger("run.seed");

  std::vector<std::string> unused;
  for (const std::string& key : scenario.GivenKeysNotRead()) {
    if (std::find(kind.run_keys.begin(), kind.run_keys.end(), key) != kind.run_keys.end()) continue;
    // Read by the distributed master and slave processes (distributed/): their transport and ROS 2 topics.
    if (distributed && (key.starts_with("dds.") || key.starts_with("ros2."))) continue;
    const ExperimentKind* owner = OwnerOfKey(key);
    if (owner && owner != &kind) {
      scenario.Fail(key, "is not used by experiment.kind = " + std::string(kind.name) + ": it is a key of " +
                             std::string(owner->name) + " (remove it, or set experiment.kind = " +
                             std::string(owner->name) + ")");
    }
    unused.push_back(key);
  }
  std::vector<std::string> warnings;
  if (!unused.empty()) {
    std::string list;
    for (const std::string& key : unused) list += (list.empty() ? "" : ", ") + key;
    warnings.push_back("not used by experiment.kind = " + std::string(kind.name) +
                       " with these settings (given for other kinds, commands or options that are off): " + list);
  }
  return warnings;
}

void AddRunMetadata(const config::Scenario& scenario, const RunResult& run, const RunOptions& options,
                    nlohmann::json& summary) {
  summary["warnings"] = run.warnings;
  summary["status"] = run.ok ? (run.interrupted ? "interrupted" : "ok") : "failed";
  summary["interrupted"] = run.interrupted;
  if (!run.ok) summary["error"] = run.message;
  summary["log_rows"] = run.rows;
  summary["seed"] = scenario.GetInteger("run.seed");
  summary["wall_time_s"] = run.wall_time_s;
  summary["real_time_factor"] = run.real_time_factor;
  summary["nanoteleop_version"] = NANOTELEOP_VERSION;
  summary["git_revision"] = NANOTELEOP_GIT_REVISION;
  summary["scenario_file"] = options.scenario_file;
}

namespace {

// RunExperiment with files (options.out_dir) or in memory (files = false: options.out_dir is "").
RunResult Run(const config::Scenario& given, const RunOptions& options, bool files) {
  config::Scenario scenario = given;
  if (options.seed) scenario.ApplySet("run.seed=" + std::to_string(*options.seed));
  const bool distributed = static_cast<bool>(options.slave_peer_factory);
  if (distributed && FindExperimentKind(scenario).session_params == nullptr) {
    scenario.Fail("experiment.kind", "runs no single session, so it cannot run with its slave in another process "
                                     "(the distributed kinds: teleoperation, particle_pushing)");
  }
  // before touching the output directory
  const std::vector<std::string> key_warnings = ValidateExperiment(scenario, distributed);
  if (files) {
    PrepareOutDir(options.out_dir, options.force);
    WriteFileAtomically((fs::path(options.out_dir) / "scenario.resolved.yaml").string(),
                        scenario.ToYaml(DescribeDerivedValues(scenario)));
  }

  nlohmann::json summary;
  summary["experiment_kind"] = scenario.GetChoice("experiment.kind");
  summary["experiment_name"] = scenario.GetText("experiment.name");
  RunResult run = FindExperimentKind(scenario).run(scenario, options, summary);

  run.warnings.insert(run.warnings.begin(), key_warnings.begin(), key_warnings.end());
  if (run.max_gap_m) {
    for (std::string& warning :
         assembly::CalcInteractionWarnings(assembly::BuildInteractionSetup(scenario).params, *run.max_gap_m)) {
      run.warnings.push_back(std::move(warning));
    }
  }
  AddRunMetadata(scenario, run, options, summary);
  run.summary_json = summary.dump(2) + "\n";
  if (files) WriteFileAtomically((fs::path(options.out_dir) / "summary.json").string(), run.summary_json);
  return run;
}

}  // namespace

RunResult RunExperiment(const config::Scenario& scenario, const RunOptions& options) {
  return Run(scenario, options, true);
}

RunResult RunExperimentInMemory(const config::Scenario& scenario, const RunOptions& options) {
  RunOptions in_memory = options;
  in_memory.out_dir.clear();
  in_memory.force = false;
  in_memory.keep_log_rows = true;
  return Run(scenario, in_memory, false);
}

}  // namespace nanoteleop::runner
