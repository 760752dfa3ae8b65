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
#include "assembly/slave_setup.h"
#include "common/quantity.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "runner/derived_values.h"
#include "runner/log_writer.h"
#include "runner/particle_pushing.h"
#include "runner/piezo_tracking.h"
#include "runner/scenario_errors.h"
#include "runner/stability_map.h"
#include "runner/teleoperation.h"
#include "simulation/force_curve.h"

namespace nanoteleop::runner {
namespace fs = std::filesystem;
namespace {

// Thrown from the per-sample callback to unwind out of the force-curve driver when the stop flag is set.
struct StopRequested {};

const char* const kOurFiles[] = {"log.csv", "log.csv.partial", "summary.json", "summary.json.partial",
                                 "scenario.resolved.yaml", "scenario.resolved.yaml.partial", "force_distance.png",
                                 "tracking.png", "teleoperation.png", "pushing.png",
                                 "stability_map.png"};

void PrepareOutDir(const std::string& dir, bool force) {
  if (dir.empty()) throw std::runtime_error("no output directory given");
  std::error_code error;
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error)) throw std::runtime_error(dir + ": exists and is not a directory");
    if (!fs::is_empty(dir, error)) {
      if (!force) {
        throw std::runtime_error(dir + ": exists and is not empty; nothing was written (choose another --out, or "
                                       "--force to replace the run in it)");
      }
      for (const char* name : kOurFiles) fs::remove(fs::path(dir) / name, error);
    }
  } else {
    fs::create_directories(dir, error);
    if (error) throw std::runtime_error(dir + ": cannot create the output directory: " + error.message());
  }
}

nlohmann::json ToJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

struct ForceCurveModels {
  assembly::SlaveSetup setup;
  simulation::ForceCurveParams params;
  std::unique_ptr<simulation::SlaveModel> slave;
};

ForceCurveModels BuildForceCurveModels(const config::Scenario& scenario) {
  if (scenario.GetQuantityOrAuto("run.duration")) {
    scenario.Fail("run.duration", "must be auto for experiment.kind = force_curve (the ramps set the duration)");
  }
  ForceCurveModels models;
  AsScenarioError(scenario, [&] {
    models.setup = assembly::BuildSlaveSetup(scenario);
    models.params = assembly::BuildForceCurveParams(scenario);
    models.params.ValidateOrThrow();
    models.slave = simulation::MakeSlaveModel(models.setup.kind, models.setup.slave);
    return 0;
  });
  return models;
}

void FormatRow(std::string& line, long sequence, const simulation::ForceCurveSample& s) {
  char buffer[320];
  const int n = std::snprintf(buffer, sizeof buffer, "%ld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%s\n", sequence,
                              s.time_s, s.piezo_position_m, s.deflection_m, s.gap_m, s.force_N, s.tip_sample_force_N,
                              s.segment == simulation::ForceCurveSegment::kApproach ? "approach" : "retract");
  line.assign(buffer, static_cast<std::size_t>(std::max(n, 0)));
}

RunResult RunForceCurveExperiment(const config::Scenario& scenario, const RunOptions& options,
                                  nlohmann::json& summary) {
  ForceCurveModels models = BuildForceCurveModels(scenario);
  const simulation::ForceCurveParams& params = models.params;
  const long every = scenario.GetInteger("logging.every");
  LogWriter log((fs::path(options.out_dir) / "log.csv").string(),
                "sequence,time_s,piezo_position_m,deflection_m,gap_m,force_N,tip_sample_force_N,segment",
                scenario.GetInteger("logging.block_rows"));

  const double k = models.slave->cantilever_stiffness();
  const double a0 = models.slave->tip_sample().contact_gap();
  const double travel = (params.start - params.end) + (params.retract_end - params.end);
  // Running results from the samples, so an interrupted run still reports what it saw.
  double adhesion_energy = 0.0;
  double sample_pull_off = 0.0;
  double max_indentation = 0.0;
  double last_time = 0.0;
  std::optional<simulation::ForceCurveSample> previous_retract;
  long sequence = 0;
  std::string line;
  double max_gap = -std::numeric_limits<double>::infinity();
  const auto on_sample = [&](const simulation::ForceCurveSample& sample) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) throw StopRequested{};
    max_gap = std::max(max_gap, sample.gap_m);
    if (sequence % every == 0) {
      FormatRow(line, sequence, sample);
      log.Append(line);
    }
    ++sequence;
    last_time = sample.time_s;
    max_indentation = std::max(max_indentation, a0 - sample.gap_m);
    if (sample.segment == simulation::ForceCurveSegment::kRetract) {
      const double adhesive = std::max(-sample.force_N, 0.0);
      sample_pull_off = std::max(sample_pull_off, adhesive);
      if (previous_retract) {
        const double previous_adhesive = std::max(-previous_retract->force_N, 0.0);
        adhesion_energy += 0.5 * (adhesive + previous_adhesive) *
                           (sample.piezo_position_m - previous_retract->piezo_position_m);
      }
      previous_retract = sample;
    }
    if (options.progress) {
      const double done = sample.segment == simulation::ForceCurveSegment::kApproach
                              ? params.start - sample.piezo_position_m
                              : (params.start - params.end) + (sample.piezo_position_m - params.end);
      options.progress(std::clamp(done / travel, 0.0, 1.0));
    }
  };

  RunResult run;
  const auto wall_start = std::chrono::steady_clock::now();
  simulation::ForceCurveResult result;
  try {
    result = simulation::RunForceCurve(*models.slave, params, on_sample);
  } catch (const StopRequested&) {
    run.interrupted = true;
  }
  log.Finish();
  run.rows = log.rows();
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double simulated = run.interrupted ? last_time : result.summary.simulated_time_s;
  run.real_time_factor = run.wall_time_s > 0 ? simulated / run.wall_time_s : 0.0;
  if (!run.interrupted && result.status != simulation::SlaveStatus::kOk) {
    run.ok = false;
    run.message = "slave model failed: " + result.message;
  }

  if (sequence > 0) run.max_gap_m = max_gap;
  const auto& s = result.summary;
  std::optional<double> jump_piezo, jump_gap, jump_force;
  // An interrupted run reports the largest adhesion its samples saw, without a position.
  std::optional<double> pull_off = sample_pull_off;
  std::optional<double> pull_off_piezo;
  if (!run.interrupted) {
    jump_piezo = s.jump_in_piezo_position_m;
    jump_gap = s.jump_in_gap_m;
    jump_force = s.jump_in_force_N;
    pull_off = s.pull_off_force_N;
    pull_off_piezo = s.pull_off_piezo_position_m;
    max_indentation = s.max_indentation_m;
  }
  run.summary = {
      {"jump_in_piezo_position_m", jump_piezo},
      {"jump_in_gap_m", jump_gap},
      {"jump_in_force_N", jump_force},
      {"pull_off_force_N", pull_off},
      {"pull_off_piezo_position_m", pull_off_piezo},
      {"adhesion_energy_J", adhesion_energy},
      {"max_indentation_m", std::max(max_indentation, 0.0)},
  };
  for (const auto& value : run.summary) summary[value.name] = ToJson(value.value);
  summary["pull_off_status"] = run.interrupted ? "interrupted" : simulation::PullOffStatusName(s.pull_off_status);
  summary["pull_off_branch_end"] = !run.interrupted && s.pull_off_branch_end
                                       ? nlohmann::json(simulation::PullOffBranchEndName(*s.pull_off_branch_end))
                                       : nlohmann::json(nullptr);
  summary["trigger_reached"] = !run.interrupted && s.trigger_reached;
  summary["simulated_time_s"] = simulated;
  summary["model"] = models.setup.kind == simulation::SlaveModelKind::kDynamic ? "dynamic" : "quasi_static";
  summary["cantilever_stiffness_N_per_m"] = k;
  summary["cantilever_resonance_frequency_Hz"] = models.setup.slave.cantilever.resonance_frequency;
  summary["samples"] = sequence;
  return run;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(partial + ": cannot open for writing");
    out << contents;
    out.close();
    if (!out) throw std::runtime_error(partial + ": write failed");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot move into place");
}

void ValidateExperiment(const config::Scenario& scenario) {
  const std::string& kind = scenario.GetChoice("experiment.kind");
  if (kind == "force_curve") {
    BuildForceCurveModels(scenario);
    return;
  }
  if (kind == "piezo_tracking") {
    ValidatePiezoTracking(scenario);
    return;
  }
  if (kind == "teleoperation") {
    ValidateTeleoperation(scenario);
    return;
  }
  if (kind == "particle_pushing") {
    ValidateParticlePushing(scenario);
    return;
  }
  if (kind == "stability_map") {
    ValidateStabilityMap(scenario);
    return;
  }
  scenario.Fail("experiment.kind", "is not implemented yet");
}

RunResult RunExperiment(const config::Scenario& given, const RunOptions& options) {
  config::Scenario scenario = given;
  if (options.seed) scenario.ApplySet("run.seed=" + std::to_string(*options.seed));
  ValidateExperiment(scenario);  // before touching the output directory
  PrepareOutDir(options.out_dir, options.force);
  WriteFileAtomically((fs::path(options.out_dir) / "scenario.resolved.yaml").string(),
                      scenario.ToYaml(DescribeDerivedValues(scenario)));

  nlohmann::json summary;
  summary["experiment_kind"] = scenario.GetChoice("experiment.kind");
  summary["experiment_name"] = scenario.GetText("experiment.name");
  const std::string& kind = scenario.GetChoice("experiment.kind");
  RunResult run = kind == "piezo_tracking"  ? RunPiezoTrackingExperiment(scenario, options, summary)
                  : kind == "teleoperation" ? RunTeleoperationExperiment(scenario, options, summary)
                  : kind == "particle_pushing" ? RunParticlePushingExperiment(scenario, options, summary)
                  : kind == "stability_map" ? RunStabilityMapExperiment(scenario, options, summary)
                                            : RunForceCurveExperiment(scenario, options, summary);

  if (run.max_gap_m) {
    run.warnings = assembly::CalcInteractionWarnings(assembly::BuildInteractionSetup(scenario).params, *run.max_gap_m);
  }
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
  WriteFileAtomically((fs::path(options.out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  return run;
}

}  // namespace nanoteleop::runner
