// `nanoteleop force-curve`: AFM force spectroscopy on the slave plant (docs/force-curve.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/plotting.h"
#include "apps/progress_bar.h"
#include "assembly/slave_setup.h"
#include "common/error.h"
#include "common/validation.h"
#include "config/scenario_schema.h"

namespace nanoteleop::apps {
namespace {

const char* SegmentName(simulation::ForceCurveSegment segment) {
  return segment == simulation::ForceCurveSegment::kApproach ? "approach" : "retract";
}

nlohmann::json OptionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// Writes the CSV as the run goes, flushed in blocks, so a killed run leaves a readable prefix in FILE.partial;
// the finished (or failed) curve is renamed to FILE.
class CurveCsvWriter {
 public:
  explicit CurveCsvWriter(std::string path) : path_(std::move(path)), partial_(path_ + ".partial") {
    out_.open(partial_);
    if (!out_) throw common::IoError(path_ + ": cannot open for writing");
    out_ << "time_s,piezo_position_m,deflection_m,gap_m,force_N,segment\n";
  }
  void Write(const simulation::ForceCurveSample& s) {
    char line[256];
    std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g,%s\n", s.time_s, s.piezo_position_m,
                  s.deflection_m, s.gap_m, s.force_N, SegmentName(s.segment));
    out_ << line;
    if (++rows_ % 1024 == 0) out_.flush();
  }
  void Finish() {
    out_.close();
    if (!out_) throw common::IoError(path_ + ": write failed");
    if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
      throw common::IoError(path_ + ": cannot move the finished curve into place");
    }
  }
  const std::string& partial_path() const { return partial_; }

 private:
  std::string path_;
  std::string partial_;
  std::ofstream out_;
  long rows_ = 0;
};

}  // namespace

CLI::App* AddForceCurveCommand(CLI::App& app, ForceCurveOptions& options) {
  CLI::App* command = app.add_subcommand(
      "force-curve",
      "AFM force spectroscopy: approach, contact and retract of the cantilever on the slave plant (quasi-static or "
      "dynamic), with jump-in and pull-off. CSV time_s,piezo_position_m,deflection_m,gap_m,force_N,segment. See "
      "docs/force-curve.md.");
  command->add_option("scenario", options.scenario_path, "Scenario YAML file; omitted = the embedded default.")
      ->check(CLI::ExistingFile);
  command->add_option("--set", options.sets, "Override one scenario key (repeatable), e.g. --set cantilever.stiffness=\"0.1 N/m\".")
      ->allow_extra_args(false);
  command->add_option("--model", options.model, "Slave model, overrides slave.model: quasi_static or dynamic.")
      ->check(CLI::IsMember({"quasi_static", "dynamic"}));
  command->add_option("--out", options.out_path, "Write the curve CSV here (default: stdout unless --json).");
  command->add_flag("--json", options.json, "Print the summary as one JSON object on stdout.");
  command->add_option("--plot", options.plot_path, "Also draw force against piezo position as a PNG (matplotlib).");
  command->add_flag("--quiet,-q", options.quiet, "No progress bar and no summary on stderr.");
  SetExamples(command, {
                          "nanoteleop force-curve --json --out curve.csv",
                          "nanoteleop force-curve --model dynamic --set cantilever.stiffness=\"0.1 N/m\" --out curve.csv "
                          "--plot curve.png"});
  return command;
}

int RunForceCurveCommand(const ForceCurveOptions& options) {
  config::Scenario scenario(config::ScenarioSchema());
  if (!options.scenario_path.empty()) scenario.LoadYamlFile(options.scenario_path);
  for (const auto& assignment : options.sets) scenario.ApplySet(assignment);
  if (!options.model.empty()) scenario.ApplySet("slave.model=" + options.model);

  const assembly::SlaveSetup setup = assembly::BuildSlaveSetup(scenario);
  const simulation::ForceCurveParams params = assembly::BuildForceCurveParams(scenario);
  std::unique_ptr<simulation::SlaveModel> slave;
  try {
    params.ValidateOrThrow();
    slave = simulation::MakeSlaveModel(setup.kind, setup.slave);
  } catch (const common::ValidationError& error) {
    const std::string origin = options.scenario_path.empty() ? "scenario" : options.scenario_path;
    throw config::ScenarioError(origin + ": " + error.what());
  }

  std::optional<CurveCsvWriter> file_writer;
  if (!options.out_path.empty()) file_writer.emplace(options.out_path);
  const bool csv_to_stdout = options.out_path.empty() && !options.json;
  const std::string plot_table = options.plot_path.empty() ? "" : options.plot_path + ".csv.partial";
  std::optional<CurveCsvWriter> plot_writer;
  if (!plot_table.empty()) plot_writer.emplace(options.plot_path + ".csv");
  if (csv_to_stdout) std::cout << "time_s,piezo_position_m,deflection_m,gap_m,force_N,segment\n";

  const double travel = (params.start - params.end) + (params.retract_end - params.end);
  ProgressBar progress("force-curve", !options.quiet && ::isatty(STDERR_FILENO));
  double max_gap = -std::numeric_limits<double>::infinity();
  const auto on_sample = [&](const simulation::ForceCurveSample& sample) {
    max_gap = std::max(max_gap, sample.gap_m);
    if (file_writer) file_writer->Write(sample);
    if (plot_writer) plot_writer->Write(sample);
    if (csv_to_stdout) {
      char line[256];
      std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g,%s\n", sample.time_s, sample.piezo_position_m,
                    sample.deflection_m, sample.gap_m, sample.force_N, SegmentName(sample.segment));
      std::cout << line;
    }
    const double done = sample.segment == simulation::ForceCurveSegment::kApproach
                            ? params.start - sample.piezo_position_m
                            : (params.start - params.end) + (sample.piezo_position_m - params.end);
    progress.Update(done / travel);
  };
  const simulation::ForceCurveResult result = simulation::RunForceCurve(*slave, params, on_sample);
  progress.Finish();
  if (file_writer) file_writer->Finish();

  const auto& summary = result.summary;
  const std::vector<std::string> warnings = assembly::CalcInteractionWarnings(setup.interaction.params, max_gap);
  for (const std::string& warning : warnings) std::cerr << "nanoteleop: warning: " << warning << "\n";
  if (options.json) {
    nlohmann::json json = {
        {"model", setup.kind == simulation::SlaveModelKind::kDynamic ? "dynamic" : "quasi_static"},
        {"status", result.status == simulation::SlaveStatus::kOk ? "ok" : "failed"},
        {"jump_in_piezo_position_m", OptionalNumber(summary.jump_in_piezo_position_m)},
        {"jump_in_gap_m", OptionalNumber(summary.jump_in_gap_m)},
        {"jump_in_force_N", OptionalNumber(summary.jump_in_force_N)},
        {"pull_off_force_N", OptionalNumber(summary.pull_off_force_N)},
        {"pull_off_piezo_position_m", OptionalNumber(summary.pull_off_piezo_position_m)},
        {"pull_off_status", simulation::PullOffStatusName(summary.pull_off_status)},
        {"pull_off_branch_end", summary.pull_off_branch_end
                                    ? nlohmann::json(simulation::PullOffBranchEndName(*summary.pull_off_branch_end))
                                    : nlohmann::json(nullptr)},
        {"max_indentation_m", summary.max_indentation_m},
        {"trigger_reached", summary.trigger_reached},
        {"wall_time_s", summary.wall_time_s},
        {"simulated_time_s", summary.simulated_time_s},
        {"real_time_factor", summary.real_time_factor},
        {"cantilever_stiffness_N_per_m", setup.slave.cantilever.stiffness},
        {"cantilever_resonance_frequency_Hz", setup.slave.cantilever.resonance_frequency},
        {"num_samples", result.samples.size()},
        {"num_events", result.events.size()},
        {"num_events_dropped", summary.num_events_dropped},
        {"warnings", warnings},
    };
    if (result.status != simulation::SlaveStatus::kOk) json["error"] = result.message;
    std::cout << json.dump(2) << "\n";
  }
  if (!options.quiet) {
    std::cerr << "force-curve (" << (setup.kind == simulation::SlaveModelKind::kDynamic ? "dynamic" : "quasi-static")
              << ", k_c = " << common::FormatQuantity(setup.slave.cantilever.stiffness, "N/m") << "): ";
    if (summary.jump_in_piezo_position_m) {
      std::cerr << "jump-in at piezo " << common::FormatQuantity(*summary.jump_in_piezo_position_m, "m") << " (gap "
                << common::FormatQuantity(*summary.jump_in_gap_m, "m") << ", force "
                << common::FormatQuantity(*summary.jump_in_force_N, "N") << "); ";
    } else {
      std::cerr << "no jump-in; ";
    }
    if (summary.pull_off_force_N) {
      std::cerr << "pull-off " << common::FormatQuantity(*summary.pull_off_force_N, "N") << " at piezo "
                << common::FormatQuantity(*summary.pull_off_piezo_position_m, "m");
      if (summary.pull_off_branch_end) {
        std::cerr << " (" << simulation::PullOffBranchEndName(*summary.pull_off_branch_end) << ")";
      }
    } else {
      std::cerr << "no pull-off (" << simulation::PullOffStatusName(summary.pull_off_status) << ")";
    }
    std::cerr << "; max indentation "
              << common::FormatQuantity(summary.max_indentation_m, "m") << "; real-time factor "
              << common::FormatQuantity(summary.real_time_factor, "") << "\n";
  }
  if (plot_writer) {
    plot_writer->Finish();
    const PlotResult plot = RunPlotScript("plot_force_curve.py", {options.plot_path + ".csv", options.plot_path});
    std::remove((options.plot_path + ".csv").c_str());
    if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
  }
  if (result.status != simulation::SlaveStatus::kOk) {
    throw common::Error("slave model failed: " + result.message +
                             (options.out_path.empty() ? "" : " (the curve up to the failure is in " + options.out_path + ")"));
  }
  return 0;
}

}  // namespace nanoteleop::apps
