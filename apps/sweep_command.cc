// `nanoteleop sweep`: a parameter sweep of one scenario, in parallel, into a results table (docs/run.md).
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <thread>

#include "apps/commands.h"
#include "apps/plotting.h"
#include "apps/progress_bar.h"
#include "config/scenario_schema.h"
#include "runner/sweep.h"

namespace nanoteleop::apps {

CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& options) {
  CLI::App* command = app.add_subcommand(
      "sweep",
      "Run a scenario over the Cartesian product of --vary key=start:stop:count[:log] (values with the key's unit), "
      "in parallel. Writes OUT/run_NNNN/ per point, OUT/sweep.csv and OUT/sweep.png. See docs/run.md.");
  command->add_option("scenario", options.scenario_path, "Scenario YAML file; omitted = the embedded default.")
      ->check(CLI::ExistingFile);
  command->add_option("--vary", options.varies,
                      "key=start:stop:count[:log], repeatable, e.g. --vary environment.relative_humidity=10%:90%:9")
      ->required()
      ->allow_extra_args(false);
  command->add_option("--set", options.sets, "Override one scenario key (repeatable).")->allow_extra_args(false);
  command->add_option("--jobs,-j", options.jobs, "Parallel runs (default: the number of cores).")
      ->check(CLI::Range(1, 256));
  command->add_option("--out", options.out_dir, "Output directory (default: sweeps/<experiment.name>).");
  command->add_flag("--force", options.force, "Allow a non-empty output directory.");
  command->add_flag("--no-plot", options.no_plot, "Do not draw the plot.");
  command->add_flag("--quiet,-q", options.quiet, "No progress bar and no summary line.");
  SetExamples(command, {
                          "nanoteleop sweep experiments/humidity_sweep.yaml --vary environment.relative_humidity=10%:90%:5 "
                          "--out sweeps/rh"});
  return command;
}

int RunSweepCommand(const SweepCommandOptions& options) {
  const config::Scenario scenario = LoadScenarioWithSets(options.scenario_path, options.sets);
  std::vector<runner::SweepAxis> axes;
  for (const auto& vary : options.varies) axes.push_back(runner::ParseVary(config::ScenarioSchema(), vary));
  runner::SweepOptions sweep_options;
  sweep_options.out_dir =
      options.out_dir.empty() ? "sweeps/" + scenario.GetText("experiment.name") : options.out_dir;
  sweep_options.jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sweep_options.force = options.force;
  sweep_options.scenario_file = options.scenario_path;
  sweep_options.stop = StopOnSigint();
  ProgressBar progress("sweep", !options.quiet && ::isatty(STDERR_FILENO));
  sweep_options.progress = [&progress](double fraction) { progress.Update(fraction); };
  const runner::SweepResult result = runner::RunSweep(scenario, axes, sweep_options);
  progress.Finish();

  const std::filesystem::path dir(sweep_options.out_dir);
  if (!options.no_plot && !result.rows.empty()) {
    const PlotResult plot = RunPlotScript(
        "plot_run_sweep.py", {(dir / "sweep.csv").string(), (dir / "sweep.png").string(), std::to_string(axes.size())});
    if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
  }
  for (const auto& error : result.errors) std::cerr << "nanoteleop: run failed: " << error << "\n";
  if (!options.quiet) {
    std::cerr << "sweep: " << result.rows.size() << " runs (" << result.failed << " failed) in "
              << (dir / "sweep.csv").string() << "\n";
  }
  if (result.interrupted) {
    std::cerr << "nanoteleop: interrupted: the finished runs are in " << sweep_options.out_dir << "\n";
    return 130;
  }
  return result.failed == 0 ? 0 : 1;
}

}  // namespace nanoteleop::apps
