// `nanoteleop replay DIR`: re-run DIR/scenario.resolved.yaml and check every logged value (docs/run.md).
#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "runner/runner.h"

namespace nanoteleop::apps {

CLI::App* AddReplayCommand(CLI::App& app, ReplayCommandOptions& options) {
  CLI::App* command = app.add_subcommand(
      "replay",
      "Re-run a finished run from DIR/scenario.resolved.yaml and report whether every logged value in DIR/log.csv "
      "is reproduced (and the first row and column where not). Exit status 1 on a mismatch. See docs/run.md.");
  command->add_option("dir", options.dir, "A run directory written by nanoteleop run.")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_flag("--quiet,-q", options.quiet, "No progress bar.");
  command->add_flag("--json", options.json,
                    "Print the report as one JSON object (match, rows_compared, first_mismatch_row, column, logged, "
                    "replayed, input, message) instead of the sentence.");
  SetExamples(command, {
                          "nanoteleop replay runs/ar",
                          "nanoteleop replay runs/touch --json"});
  return command;
}

int RunReplayCommand(const ReplayCommandOptions& options) {
  ProgressBar progress("replay", !options.quiet && ::isatty(STDERR_FILENO));
  const runner::ReplayReport report =
      runner::ReplayExperiment(options.dir, [&progress](double fraction) { progress.Update(fraction); });
  progress.Finish();
  if (options.json) {
    const nlohmann::json json = {
        {"match", report.match},
        {"rows_compared", report.rows_compared},
        {"first_mismatch_row", report.first_mismatch_row >= 0 ? nlohmann::json(report.first_mismatch_row) : nullptr},
        {"column", report.column},
        {"logged", report.logged},
        {"replayed", report.replayed},
        {"input", report.input},
        {"message", report.message},
    };
    std::cout << json.dump(2) << "\n";
  } else {
    std::cout << report.message << "\n";
  }
  return report.match ? 0 : 1;
}

}  // namespace nanoteleop::apps
