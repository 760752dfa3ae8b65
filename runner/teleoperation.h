#pragma once
/// experiment.kind = teleoperation: the in-process scaled bilateral loop of session/ (operator script, device,
/// controller, transport seam, slave plant) on the teleoperated touch of session/touch_scenario.h — approach, press,
/// hold, clutch-indexed retraction through the pull-off. The session is assembly::BuildTeleoperationSetup's
/// (assembly/teleoperation_setup.h says which key sets which field); run.duration auto = the script's 16 s.
///
/// log.csv (z axis, the approach axis): sequence,time_s,master_position_m,master_force_N,operator_force_N,
/// slave_position_m,slave_reference_m,tip_force_N,tip_force_measured_N,gap_m,deflection_m,contact_state,
/// neck_formed,clutch_engaged,energy_observed_J,operator_drive_force_x_N,operator_drive_force_y_N,
/// operator_drive_force_z_N, then the x and y of the hand, stage, reference, tip force and felt force:
/// master_position_x_m, master_position_y_m, slave_position_x_m, …, master_force_y_N (docs/run.md), and the link
/// columns (runner/session_loop.h). The operator drive force (the hand force F_h without the arm's inertial term −m_a·ẍ;
/// the arm mass is integrated with the device) is written with 17 significant digits: it is the replay input
/// (RunOptions::replay_operator_drive_force), so a replay reproduces the run bit for bit.
/// Summary: felt_pull_off_force_N, felt_jump_in_force_N, force_tracking_rms_error_N,
/// position_tracking_rms_error_m, max_master_force_N, slave_pull_off_force_N, min_energy_observed_J, passive.

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "config/scenario.h"
#include "runner/derived_values.h"
#include "runner/run_log.h"
#include "runner/runner.h"
#include "session/session.h"

namespace nanoteleop::runner {

/// Builds the session (validating the controller with its scales and periods) without running it.
void ValidateTeleoperation(const config::Scenario& scenario);
/// The session a teleoperation run steps (assembly::BuildTeleoperationSetup), for ExperimentKind::session_params.
session::SessionParams TeleoperationSessionParams(const config::Scenario& scenario);
/// The slave plant's values and run.duration (auto = the script's length).
void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes);
RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary);

/// The kind's own columns of log.csv (the file comment), before runner/session_loop.h's SessionLogColumns adds the
/// session's; AppendTeleoperationFields fills them from a tick's sample. A live session (live/) logs with both.
std::span<const LogColumn> TeleoperationLogColumns();
void AppendTeleoperationFields(const session::SessionSample& sample, RunLog::RowAppender& row);
/// The kind's values of summary.json (the file comment) and RunResult::summary, from the session after its run.
void AddTeleoperationSummary(const session::Session& session, RunResult& run, nlohmann::json& summary);
/// summary.json of a teleoperation session run outside RunExperiment (a live session, live/live_session.h):
/// experiment_kind and experiment_name, the kind's values (AddTeleoperationSummary), `section_values` as the object
/// `section` (name → number, null when absent), then the run's metadata (AddRunMetadata). Sets run.summary and
/// run.summary_json and returns the text.
std::string TeleoperationSummaryJson(const config::Scenario& scenario, const session::Session& session,
                                     RunResult& run, const RunOptions& options, const std::string& section,
                                     const std::vector<SummaryValue>& section_values);

}  // namespace nanoteleop::runner
