#pragma once
/// experiment.kind = teleoperation: the in-process scaled bilateral loop of session/ (operator script, device,
/// controller, transport seam, slave plant) on the reference teleoperated touch of session/touch_scenario.h —
/// approach, press, hold, clutch-indexed retraction through the pull-off.
///
/// The script is the reference touch (hold, approach, press, hold, clutch-indexed retraction) laid out in handle
/// coordinates from the scenario's scale factors; everything physical is the scenario's: tip.*, sample.*,
/// environment.*, interaction.*, cantilever.*, piezo.z.*, slave.model, master.* (mass, damping, max_force,
/// coulomb_friction, encoder_resolution), operator.* (mass, damping, stiffness), scaling.* (position along z,
/// position_lateral along x and y, force), controller.* (architecture and its gains; force_filter_cutoff is a
/// first-order H_f on the reflected force), loop.rate, run.seed, run.duration (auto = the script's 16 s).
///
/// log.csv (z axis, the approach axis): sequence,time_s,master_position_m,master_force_N,operator_force_N,
/// slave_position_m,slave_reference_m,tip_force_N,tip_force_measured_N,gap_m,deflection_m,contact_state,
/// neck_formed,clutch_engaged,energy_observed_J,operator_drive_force_x_N,operator_drive_force_y_N,
/// operator_drive_force_z_N. The operator drive force (the hand force F_h without the arm's inertial term −m_a·ẍ;
/// the arm mass is integrated with the device) is written with 17 significant digits: it is the replay input
/// (RunOptions::replay_operator_drive_force), so a replay reproduces the run bit for bit.
/// Summary: felt_pull_off_force_N, felt_jump_in_force_N, force_tracking_rms_error_N,
/// position_tracking_rms_error_m, max_master_force_N, slave_pull_off_force_N, min_energy_observed_J, passive.

#include <nlohmann/json_fwd.hpp>

#include "config/scenario.h"
#include "runner/derived_values.h"
#include "runner/runner.h"

#ifdef NANOTELEOP_HAVE_SESSION
#include "session/session.h"
#endif

namespace nanoteleop::runner {

/// False when the session module is not part of this build (the kind is then refused).
bool TeleoperationAvailable();
#ifdef NANOTELEOP_HAVE_SESSION
/// The session of the scenario: the reference touch script (session/touch_scenario.h) laid out with the
/// scenario's scale factors, and the scenario's tip, sample, interaction, cantilever, z piezo, master device,
/// operator, controller, loop rate, seed and duration. Throws config::ScenarioError.
session::SessionParams BuildTeleoperationParams(const config::Scenario& scenario);
#endif
void ValidateTeleoperation(const config::Scenario& scenario);
/// The slave plant's values and run.duration (auto = the script's length).
void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes);
RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary);

}  // namespace nanoteleop::runner
