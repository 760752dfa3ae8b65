// nanoteleop: scaled bilateral teleoperation simulator for AFM nanomanipulation.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "apps/commands.h"
#include "common/error.h"
#include "identification/process_setup.h"

int main(int argc, char** argv) {
  using namespace nanoteleop::apps;
  // Ceres' glog warnings off stderr (fits report failures in one line) and malloc thresholds that keep the large
  // per-file buffers for reuse (identification/process_setup.h).
  nanoteleop::identification::ConfigureProcessForFits();
  CLI::App app{
      "nanoteleop — simulator for scaled bilateral teleoperation in micro/nanomanipulation.\n"
      "Nano side: van der Waals, capillary and electrostatic forces, contact mechanics. Values carry units "
      "(\"20 nm\", \"0.2 N/m\"). See docs/ for every command, key and output."};
  app.set_version_flag("--version", NANOTELEOP_VERSION);
  app.require_subcommand(1);

  ForcesOptions forces_options;
  KeysOptions keys_options;
  MaterialsOptions materials_options;
  ForceCurveOptions force_curve_options;
  AnalyzeOptions analyze_options;
  RunCommandOptions run_options;
  RunCommandOptions master_options;
  SlaveCommandOptions slave_options;
  ReplayCommandOptions replay_options;
  SweepCommandOptions sweep_options;
  IdentifyCommandOptions identify_options;
  InspectOptions inspect_options;
  ViewCommandOptions view_options;
  SessionCommandOptions session_options;
  CLI::App* forces = AddForcesCommand(app, forces_options);
  CLI::App* keys = AddKeysCommand(app, keys_options);
  CLI::App* materials = AddMaterialsCommand(app, materials_options);
  CLI::App* force_curve = AddForceCurveCommand(app, force_curve_options);
  CLI::App* analyze = AddAnalyzeCommand(app, analyze_options);
  CLI::App* run = AddRunCommand(app, run_options);
  CLI::App* master = AddMasterCommand(app, master_options);
  CLI::App* slave = AddSlaveCommand(app, slave_options);
  CLI::App* replay = AddReplayCommand(app, replay_options);
  CLI::App* sweep = AddSweepCommand(app, sweep_options);
  CLI::App* identify = AddIdentifyCommand(app, identify_options);
  CLI::App* inspect = AddInspectCommand(app, inspect_options);
  CLI::App* view = AddViewCommand(app, view_options);
  CLI::App* session = AddSessionCommand(app, session_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nanoteleop: error: " << e.what() << " (see nanoteleop --help)\n";
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  }

  try {
    if (forces->parsed()) return RunForcesCommand(forces_options);
    if (keys->parsed()) return RunKeysCommand(keys_options);
    if (materials->parsed()) return RunMaterialsCommand(materials_options);
    if (force_curve->parsed()) return RunForceCurveCommand(force_curve_options);
    if (analyze->parsed()) return RunAnalyzeCommand(analyze_options);
    if (run->parsed()) return RunRunCommand(run_options);
    if (master->parsed()) return RunRunCommand(master_options);
    if (slave->parsed()) return RunSlaveCommand(slave_options);
    if (replay->parsed()) return RunReplayCommand(replay_options);
    if (sweep->parsed()) return RunSweepCommand(sweep_options);
    if (identify->parsed()) return RunIdentifyCommand(identify_options);
    if (inspect->parsed()) return RunInspectCommand(inspect_options);
    if (view->parsed()) return RunViewCommand(view_options);
    if (session->parsed()) return RunSessionCommand(session_options);
  } catch (const nanoteleop::common::Error& error) {
    std::cerr << "nanoteleop: error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    // Not the library family: a bug (std::logic_error) or a failure no library turned into a message.
    std::cerr << "nanoteleop: internal error: " << error.what() << "\n";
    return 70;  // EX_SOFTWARE (sysexits.h)
  }
  return 0;
}
