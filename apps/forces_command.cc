// `nanoteleop forces`: force–distance table of a tip–sample pair (docs/forces.md).
#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/forces_table.h"
#include "assembly/interaction_setup.h"
#include "apps/plotting.h"
#include "common/error.h"
#include "common/quantity.h"
#include "common/validation.h"
#include "config/scenario_schema.h"

namespace nanoteleop::apps {

CLI::App* AddForcesCommand(CLI::App& app, ForcesOptions& options) {
  CLI::App* command = app.add_subcommand(
      "forces",
      "Force–distance table of the tip–sample interaction: every term (van der Waals, capillary on approach and "
      "on retract, electrostatic, contact) at each gap, as CSV in N. See docs/forces.md.");
  command->add_option("scenario", options.scenario_path,
                      "Scenario YAML file (docs/scenario.md); omitted = the embedded default scenario.")
      ->check(CLI::ExistingFile);
  command->add_option("--set", options.sets,
                      "Override one scenario key, e.g. --set tip.radius=\"10 nm\" (repeatable; `nanoteleop keys` "
                      "lists them).")
      ->allow_extra_args(false);
  command->add_option("--gaps", options.gaps, "Comma-separated gaps with units, e.g. \"0.5 nm,1 nm,2 nm\".");
  command->add_option("--from", options.from, "First gap of an even grid (with unit; default: 0 nm).");
  command->add_option("--to", options.to, "Last gap of an even grid (with unit; default: 5 nm).");
  command->add_option("--points", options.points, "Number of grid points (default: 51).");
  command->add_option("--out", options.out_path, "Write the CSV to this file instead of stdout.");
  command->add_option("--plot", options.plot_path,
                      "Also draw the table as a PNG (needs python3-matplotlib; a warning if it is missing).");
  command->add_flag("--quiet,-q", options.quiet, "Do not print the derived quantities on stderr.");
  SetExamples(command, {
                          "nanoteleop forces --gaps \"0.5 nm,1 nm,2 nm\"",
                          "nanoteleop forces experiments/scenarios/gold_in_humid_air.yaml "
                          "--from \"0 nm\" --to \"3 nm\" "
                          "--points 31 --out forces.csv"});
  return command;
}

int RunForcesCommand(const ForcesOptions& options) {
  config::Scenario scenario(config::ScenarioSchema());
  if (!options.scenario_path.empty()) scenario.LoadYamlFile(options.scenario_path);
  for (const auto& assignment : options.sets) scenario.ApplySet(assignment);

  std::vector<double> gaps;
  if (!options.gaps.empty()) {
    gaps = ParseGapList(options.gaps, "--gaps");
  } else {
    gaps = MakeGapRange(common::ParseQuantityAs(options.from, common::dimensions::kLength, "--from"),
                        common::ParseQuantityAs(options.to, common::dimensions::kLength, "--to"), options.points);
  }

  const assembly::InteractionSetup setup = assembly::BuildInteractionSetup(scenario);
  std::unique_ptr<contact::TipSampleContact> model;
  try {
    model = std::make_unique<contact::TipSampleContact>(setup.params);
  } catch (const common::ValidationError& error) {
    const std::string origin = options.scenario_path.empty() ? "scenario" : options.scenario_path;
    throw config::ScenarioError(origin + ": " + error.what());
  }
  const double tip_radius = setup.params.interaction.van_der_waals.tip_radius;
  std::vector<ForceRow> rows;
  rows.reserve(gaps.size());
  for (double gap : gaps) {
    if (!(gap > -tip_radius)) {
      throw common::ValidationError("gap " + common::FormatQuantity(gap, "m") + " must be > -tip.radius (" +
                                  common::FormatQuantity(-tip_radius, "m") + ")");
    }
    rows.push_back(EvaluateForceRow(*model, gap));
  }

  if (!options.quiet) std::cerr << assembly::DescribeInteraction(setup, *model);
  if (!gaps.empty()) {
    const double max_gap = *std::max_element(gaps.begin(), gaps.end());
    for (const std::string& warning : assembly::CalcInteractionWarnings(setup.params, max_gap)) {
      std::cerr << "nanoteleop: warning: " << warning << "\n";
    }
  }
  if (!options.plot_path.empty()) {
    const std::string table = options.plot_path + ".csv.partial";
    {
      std::ofstream out(table);
      if (!out) throw common::IoError(options.plot_path + ": cannot write next to the plot");
      WriteForcesCsv(out, rows);
    }
    const PlotResult plot = RunPlotScript("plot_forces.py", {table, options.plot_path, "--title",
                                                             setup.tip_material + " tip on " + setup.sample_material});
    std::remove(table.c_str());
    if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
  }
  if (options.out_path.empty()) {
    WriteForcesCsv(std::cout, rows);
    std::cout.flush();
    if (!std::cout) throw common::IoError("cannot write the table to stdout");
  } else {
    // Written to a temporary name first so a failure never leaves a truncated table under the final name.
    const std::string temporary = options.out_path + ".partial";
    {
      std::ofstream out(temporary);
      if (!out) throw common::IoError(options.out_path + ": cannot open for writing");
      WriteForcesCsv(out, rows);
      out.close();
      if (!out) throw common::IoError(options.out_path + ": write failed");
    }
    if (std::rename(temporary.c_str(), options.out_path.c_str()) != 0) {
      throw common::IoError(options.out_path + ": cannot move the finished table into place");
    }
  }
  return 0;
}

}  // namespace nanoteleop::apps
