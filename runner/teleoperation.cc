#include "runner/teleoperation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/validation.h"
#include "runner/log_writer.h"

#ifdef NANOTELEOP_HAVE_SESSION
#include "assembly/scenario_errors.h"
#include "assembly/teleoperation_setup.h"
#include "runner/session_loop.h"
#include "session/session.h"
#endif

namespace nanoteleop::runner {

#ifdef NANOTELEOP_HAVE_SESSION

bool TeleoperationAvailable() { return true; }

void ValidateTeleoperation(const config::Scenario& scenario) {
  // Building the session also validates the controller with the session's scales and periods, and finds the
  // slave's initial equilibrium.
  const assembly::TeleoperationSetup setup = assembly::BuildTeleoperationSetup(scenario);
  assembly::AsScenarioError(scenario, [&] {
    session::Session probe(setup.params);
    return 0;
  });
}

RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary) {
  session::SessionParams params = assembly::BuildTeleoperationSetup(scenario).params;
  ApplyReplayInput(options, params);
  const long every = scenario.GetInteger("logging.every");
  LogWriter log((std::filesystem::path(options.out_dir) / "log.csv").string(),
                "sequence,time_s,master_position_m,master_force_N,operator_force_N,slave_position_m,"
                "slave_reference_m,tip_force_N,tip_force_measured_N,gap_m,deflection_m,contact_state,neck_formed,"
                "clutch_engaged,energy_observed_J,operator_drive_force_x_N,operator_drive_force_y_N,"
                "operator_drive_force_z_N",
                scenario.GetInteger("logging.block_rows"));
  session::Session session(params);
  char line[512];
  const auto format = [&line](const session::SessionSample& s) {
    const int n = std::snprintf(
        line, sizeof line,
        "%llu,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%d,%d,%d,%.12g,%.17g,%.17g,%.17g\n",
        static_cast<unsigned long long>(s.sequence), s.time_s, s.p_MH[2], s.f_H_M[2], s.f_human[2], s.p_ST[2],
        s.p_ST_reference[2], s.f_T_S[2], s.f_T_S_measured[2], s.gap_m, s.deflection_m, s.in_contact ? 1 : 0,
        s.neck_formed ? 1 : 0, s.clutch_engaged ? 1 : 0, s.energy_observed_J[2], s.f_operator_drive[0],
        s.f_operator_drive[1], s.f_operator_drive[2]);
    return std::string_view(line, static_cast<std::size_t>(std::max(n, 0)));
  };
  RunResult run = RunSessionLoop(session, options, every, log, [](const session::SessionSample&) {}, format);
  const session::SessionSummary s = session.summary();
  run.summary = {
      {"felt_pull_off_force_N", s.felt_pull_off_force_N},
      {"felt_jump_in_force_N", s.jump_in_detected ? std::optional<double>(s.felt_jump_in_force_N) : std::nullopt},
      {"force_tracking_rms_error_N", s.force_tracking_rms_N},
      {"position_tracking_rms_error_m", s.position_tracking_rms_m},
      {"max_master_force_N", s.max_master_force_N},
      {"slave_pull_off_force_N", s.slave_pull_off_force_N},
      {"slave_jump_in_force_N", s.jump_in_detected ? std::optional<double>(s.slave_jump_in_force_N) : std::nullopt},
      {"min_energy_observed_J", s.min_energy_observed_J},
  };
  for (const auto& value : run.summary) {
    summary[value.name] = value.value ? nlohmann::json(*value.value) : nlohmann::json(nullptr);
  }
  summary["passive"] = s.passive;
  summary["jump_in_detected"] = s.jump_in_detected;
  summary["simulated_time_s"] = s.simulated_time_s;
  summary["samples"] = s.num_ticks;
  summary["stale_feedback_ticks"] = s.stale_feedback_ticks;
  summary["device_saturated_ticks"] = s.device_saturated_ticks;
  return run;
}

void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  const assembly::TeleoperationSetup setup = assembly::BuildTeleoperationSetup(scenario);
  NoteSlavePlantValues(scenario, setup.slave, notes);
  NoteIfAuto(scenario, notes, "run.duration", common::FormatQuantity(setup.duration_s, "s"));
}

#else

bool TeleoperationAvailable() { return false; }
void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  DescribeSlavePlantValues(scenario, notes);
}
void ValidateTeleoperation(const config::Scenario& scenario) {
  scenario.Fail("experiment.kind", "needs the session module, which is not part of this build");
}
RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions&, nlohmann::json&) {
  ValidateTeleoperation(scenario);
  return {};
}

#endif

}  // namespace nanoteleop::runner
