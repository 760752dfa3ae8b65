#pragma once
/// Scenario → the closed loop of session/ (session::SessionParams) for the teleoperation kind: the teleoperated touch
/// of session/touch_scenario.h (approach, press, hold, clutch-indexed retraction) laid out from scenario keys.
///
/// Every field is the struct's own default (session/session_params.h) unless a key sets it:
///   loop_rate_hz ← loop.rate; seed ← run.seed; scaling.scale_factors ← scaling.position (z),
///   scaling.position_lateral (x, y), scaling.force; slave.model, slave.slave.{tip_sample, cantilever, piezo} ←
///   BuildSlaveSetup (tip.*, sample.*, environment.*, interaction.*, cantilever.*, piezo.z.*, slave.model), and the
///   sensor calibrated with its k_c; master.device = HapticDevice3Params ← master.mass, damping, max_force,
///   coulomb_friction, encoder_resolution; master.human ← operator.mass, damping, stiffness; controller ←
///   controller.* (force_filter_cutoff is a first-order H_f sampled at the loop period) with master.mass/damping in
///   the four-channel master model; link.command / link.feedback ← link.* with the per-direction overrides
///   link.command.* / link.feedback.* (auto = the shared key; outages "start duration" pairs separated by ';', none =
///   no outage), link_seed ← link.seed (auto: nullopt, the run seed); force_feedback ← controller.force_feedback
///   and, with local_model only, local_model ← controller.local_model.rate (auto: 0, the loop rate; refused above
///   loop.rate or not dividing it), .time_constant, .min_position_spread (local_model with position_position is
///   refused: its law reads no force; so is it with passivity.method = wave_variables: the wave sets the force); intention and master.clutch ← session::MakeTouchScript from operator.touch.* (master.clutch ← scaling.clutch_toggle_at when set),
///   α_p along z, the felt stiffness α_f·α_p·k_c and the struct's initial stage height; duration_s ← run.duration
///   (auto: 0, the script's length).

#include <string>
#include <vector>

#include "assembly/slave_setup.h"
#include "config/scenario.h"
#include "session/session_params.h"

namespace nanoteleop::assembly {

/// The teleoperation session of a scenario and the values it resolved.
struct TeleoperationSetup {
  SlaveSetup slave;                ///< the slave plant with its derived values
  session::SessionParams params;  ///< validated
  double duration_s = 0.0;         ///< the run's duration, s: run.duration, or auto = the touch script's length
};

/// The session of `scenario` without an operator script (no intention, clutch or duration; initial_p_ST the
/// struct's): loop, seed, scaling, the slave of `slave`, master device, operator, controller and link. Not validated
/// as a whole (the link keys are: a config::ScenarioError naming the key in effect, e.g. link.command.jitter above
/// link.delay): the caller adds its script and validates (BuildTeleoperationSetup, BuildPushingSetup).
session::SessionParams BuildClosedLoopParams(const config::Scenario& scenario, const SlaveSetup& slave);

/// The load-time warnings of the session's force feedback (empty for the measured force): with the local force model
/// (docs/models.md §10.7) the felt stiffness α_f·α_p·G of any gradient the model may send (|G| ≤ the
/// MakeSessionLocalModelParams bound) against the Colgate–Schenkel bound 2·b_m/T of the master device (§10.2).
std::vector<std::string> CalcForceFeedbackWarnings(const session::SessionParams& params);

/// Throws config::ScenarioError naming the key (a schema rule or an inconsistent combination) or the scenario file
/// and the parameter's own rule (a model validation).
TeleoperationSetup BuildTeleoperationSetup(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
