#include "runner/teleoperation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/validation.h"
#include "runner/log_writer.h"

#include "assembly/scenario_errors.h"
#include "assembly/teleoperation_setup.h"
#include "runner/session_loop.h"
#include "session/session.h"

namespace nanoteleop::runner {

void ValidateTeleoperation(const config::Scenario& scenario) {
  // Building the session also validates the controller with the session's scales and periods, and finds the
  // slave's initial equilibrium.
  const assembly::TeleoperationSetup setup = assembly::BuildTeleoperationSetup(scenario);
  assembly::AsScenarioError(scenario, [&] {
    session::Session probe(setup.params);
    return 0;
  });
}

namespace {

// log.csv of a teleoperation run (docs/run.md): the z channels, the contact flags, the per-tick operator drive
// force (exact: `replay` feeds it back), then the x and y of the hand, stage, reference, tip and felt force.
constexpr LogColumn kTeleoperationColumns[] = {
    {"sequence", "", LogColumnKind::kInteger},
    {"time_s", "s", LogColumnKind::kReal},
    {"master_position_m", "m", LogColumnKind::kReal},
    {"master_force_N", "N", LogColumnKind::kReal},
    {"operator_force_N", "N", LogColumnKind::kReal},
    {"slave_position_m", "m", LogColumnKind::kReal},
    {"slave_reference_m", "m", LogColumnKind::kReal},
    {"tip_force_N", "N", LogColumnKind::kReal},
    {"tip_force_measured_N", "N", LogColumnKind::kReal},
    {"gap_m", "m", LogColumnKind::kReal},
    {"deflection_m", "m", LogColumnKind::kReal},
    {"contact_state", "", LogColumnKind::kInteger},
    {"neck_formed", "", LogColumnKind::kInteger},
    {"clutch_engaged", "", LogColumnKind::kInteger},
    {"energy_observed_J", "J", LogColumnKind::kReal},
    {"operator_drive_force_x_N", "N", LogColumnKind::kExactReal},
    {"operator_drive_force_y_N", "N", LogColumnKind::kExactReal},
    {"operator_drive_force_z_N", "N", LogColumnKind::kExactReal},
    {"master_position_x_m", "m", LogColumnKind::kReal},
    {"master_position_y_m", "m", LogColumnKind::kReal},
    {"slave_position_x_m", "m", LogColumnKind::kReal},
    {"slave_position_y_m", "m", LogColumnKind::kReal},
    {"slave_reference_x_m", "m", LogColumnKind::kReal},
    {"slave_reference_y_m", "m", LogColumnKind::kReal},
    {"tip_force_x_N", "N", LogColumnKind::kReal},
    {"tip_force_y_N", "N", LogColumnKind::kReal},
    {"master_force_x_N", "N", LogColumnKind::kReal},
    {"master_force_y_N", "N", LogColumnKind::kReal},
};

}  // namespace

std::span<const LogColumn> TeleoperationLogColumns() { return kTeleoperationColumns; }

void AppendTeleoperationFields(const session::SessionSample& s, RunLog::RowAppender& row) {
  row.Integer(static_cast<long long>(s.sequence))
      .Real(s.time_s)
      .Real(s.p_MH[2])
      .Real(s.f_H_M[2])
      .Real(s.f_human[2])
      .Real(s.p_ST[2])
      .Real(s.p_ST_reference[2])
      .Real(s.f_T_S[2])
      .Real(s.f_T_S_measured[2])
      .Real(s.gap_m)
      .Real(s.deflection_m)
      .Integer(s.in_contact ? 1 : 0)
      .Integer(s.neck_formed ? 1 : 0)
      .Integer(s.clutch_engaged ? 1 : 0)
      .Real(s.energy_observed_J[2])
      .Real(s.f_operator_drive[0])
      .Real(s.f_operator_drive[1])
      .Real(s.f_operator_drive[2]);
  for (const std::array<double, 3>* v : {&s.p_MH, &s.p_ST, &s.p_ST_reference, &s.f_T_S, &s.f_H_M}) {
    row.Real((*v)[0]).Real((*v)[1]);
  }
}

void AddTeleoperationSummary(const session::Session& session, RunResult& run, nlohmann::json& summary) {
  const session::SessionParams& params = session.params();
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
  summary["link"] = SessionLinkSummary(s);
  AddSessionPassivitySummary(params, s, summary);
  AddDistributedSummary(session, summary);
  AddSessionSafetySummary(session, summary);
  summary["transparency"] = SessionTransparencySummary(s);
}

std::string TeleoperationSummaryJson(const config::Scenario& scenario, const session::Session& session,
                                     RunResult& run, const RunOptions& options, const std::string& section,
                                     const std::vector<SummaryValue>& section_values) {
  nlohmann::json summary;
  summary["experiment_kind"] = scenario.GetChoice("experiment.kind");
  summary["experiment_name"] = scenario.GetText("experiment.name");
  AddTeleoperationSummary(session, run, summary);
  nlohmann::json values = nlohmann::json::object();
  for (const SummaryValue& value : section_values) {
    values[value.name] = value.value ? nlohmann::json(*value.value) : nlohmann::json(nullptr);
  }
  summary[section] = std::move(values);
  AddRunMetadata(scenario, run, options, summary);
  run.summary_json = summary.dump(2) + "\n";
  return run.summary_json;
}

RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary) {
  session::SessionParams params = assembly::BuildTeleoperationSetup(scenario).params;
  ApplySessionRunOptions(options, params);
  const long every = scenario.GetInteger("logging.every");
  session::Session session(params, options.slave_peer_factory);
  const long block_rows = scenario.GetInteger("logging.block_rows");
  const auto observe = [](const session::SessionSample&) {};
  RunResult run = RunSessionLoop(session, options, every, block_rows, TeleoperationLogColumns(), observe,
                                 AppendTeleoperationFields);
  AddTeleoperationSummary(session, run, summary);
  return run;
}

session::SessionParams TeleoperationSessionParams(const config::Scenario& scenario) {
  return assembly::BuildTeleoperationSetup(scenario).params;
}

void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  const assembly::TeleoperationSetup setup = assembly::BuildTeleoperationSetup(scenario);
  NoteSlavePlantValues(scenario, setup.slave, notes);
  NoteIfAuto(scenario, notes, "run.duration", common::FormatQuantity(setup.duration_s, "s"));
}

}  // namespace nanoteleop::runner
