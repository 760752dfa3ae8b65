#pragma once
/// Scenario → the cells of the delay-robustness map (experiment.kind = delay_robustness, runner/delay_robustness.h):
/// the grid of the delay_robustness.* keys and, per cell (environment, method, one-way delay, loss probability), the
/// session BuildTeleoperationSetup builds from the scenario with
///   link.delay = the cell's delay, link.loss_probability = its loss, link.loss_burst_length =
///   delay_robustness.loss_burst_length (both directions: the per-direction overrides of these three keys must stay
///   auto), run.duration = delay_robustness.duration, and passivity.method = the cell's method (the scenario's own
///   must stay observer);
/// and the environment's operator script and slave, each ending in a hold of the hand from kHoldStart_s to the end
/// (the intention constant, so whatever the hand and the stage do there is the loop's own motion):
///   free_space      the stage starts delay_robustness.free_space_clearance above the sample; the hand holds 0.2 s,
///                   moves in 0.8 s to (operator.touch.lateral_offset, 0, 0) (30 mm down: 30 nm at α_p = 1e-6),
///                   back to its start in 1.5 s, and holds — the tip never comes near the sample;
///   hard_contact    the touch script (session/touch_scenario.h: hold 0.2 s, approach 0.8 s, press 1.5 s to
///                   operator.touch.press_force) with a stiff lever, cantilever.stiffness =
///                   delay_robustness.hard_contact_stiffness, so the felt stiffness α_f·α_p·k_e is high; the press
///                   hold lasts to the end (operator.touch.press_hold = duration − 2.5 s, no retraction);
///   jump_to_contact the same script with the scenario's own (soft) lever: the tip snaps into contact on the
///                   approach to the surface and is held pressed.
/// Methods: the passivity layers of passivity.method (teleop::PassivityMethod, docs/models.md §10.6):
///   observer        the passivity observer only (no control): the uncontrolled reference;
///   one_port        the observer with the one-port passivity controller on the master, which dissipates the
///                   deficit it observes (with the slave values as received) as added damping;
///   two_port        the two-port time-domain passivity approach on the delayed channel;
///   wave_variables  scaled wave variables (controller.architecture = force_reflecting);
///   local_model     controller.force_feedback = local_model with the observer only (no passivity control): the
///                   master renders the slave's
///                   local force model at the position it commands (docs/models.md §10.7) instead of the delayed
///                   measured force (the scenario's own controller.force_feedback must stay measured).
/// Grid order: environment, method, delay, loss (fastest).

#include <string>
#include <string_view>
#include <vector>

#include "config/scenario.h"
#include "session/session_params.h"

namespace nanoteleop::assembly {

enum class DelayEnvironment { kFreeSpace, kHardContact, kJumpToContact };
/// "free_space", "hard_contact", "jump_to_contact".
std::string_view DelayEnvironmentName(DelayEnvironment environment) noexcept;
/// Throws common::ValidationError naming "delay_robustness environment" and the names allowed.
DelayEnvironment ParseDelayEnvironment(std::string_view name);

enum class DelayRobustnessMethod { kObserver, kOnePort, kTwoPort, kWaveVariables, kLocalModel };
/// "observer", "one_port", "two_port", "wave_variables" (the passivity.method names), "local_model".
std::string_view DelayRobustnessMethodName(DelayRobustnessMethod method) noexcept;
/// Throws common::ValidationError naming "delay_robustness method" and the names allowed.
DelayRobustnessMethod ParseDelayRobustnessMethod(std::string_view name);
/// A method's part in the experiment's claim (runner/delay_robustness.h):
///   kNone            no passivity controller acts: observer, and local_model (it changes the rendered force, not
///                    the energy): the cells "without control";
///   kOnePort         the one-port controller, whose observer sees the slave's power only as it arrives: the
///                    undelayed design, mapped as a baseline;
///   kDelayedChannel  passivity on the delayed channel itself (two_port, wave_variables): the claim "bounded in every
///                    cell" is about these.
enum class DelayMethodRole { kNone, kOnePort, kDelayedChannel };
DelayMethodRole RoleOf(DelayRobustnessMethod method) noexcept;
/// "none", "one_port_baseline", "delayed_channel".
std::string_view DelayMethodRoleName(DelayMethodRole role) noexcept;
/// True when a passivity controller acts (role kOnePort or kDelayedChannel).
bool IsControlled(DelayRobustnessMethod method) noexcept;

/// When the final hold of every environment's script starts, s (hold 0.2 + approach 0.8 + press or return 1.5).
inline constexpr double kDelayRobustnessHoldStart_s = 2.5;

/// The grid and the verdict thresholds of the delay_robustness.* keys (runner/delay_robustness.h uses them).
struct DelayRobustnessGrid {
  std::vector<double> delays_s;            ///< one-way delays, s, ascending
  std::vector<double> loss_probabilities;  ///< ascending, in [0, 1)
  double loss_burst_length = 1.0;          ///< Gilbert–Elliott mean burst, >= 1
  std::vector<DelayEnvironment> environments;
  std::vector<DelayRobustnessMethod> methods;
  double cell_duration_s = 0.0;        ///< s, >= kDelayRobustnessHoldStart_s + 2·window_s
  double window_s = 0.0;               ///< length of the early and the late window of the final hold, s
  double energy_tolerance_J = 0.0;     ///< ε of the energy verdict, J (master scale)
  double max_growth_ratio = 0.0;       ///< late/early amplitude above which an oscillation counts as growing
  double amplitude_floor_m = 0.0;      ///< hand amplitude below which no oscillation counts, m
  double hard_contact_stiffness = 0.0;   ///< k_c of the hard contact's lever, N/m
  double free_space_clearance_m = 0.0;   ///< initial tip height above the sample in free space, m
};

/// Throws config::ScenarioError naming the key (also run.duration other than auto and a per-direction override of a
/// swept link key).
DelayRobustnessGrid BuildDelayRobustnessGrid(const config::Scenario& scenario);

struct DelayRobustnessCell {
  DelayEnvironment environment = DelayEnvironment::kFreeSpace;
  DelayRobustnessMethod method = DelayRobustnessMethod::kObserver;
  double delay_s = 0.0;
  double loss_probability = 0.0;
};

/// "delay_robustness cell <environment>, <method>, delay <d> s, loss <p>" (17 digits), the prefix of a refusal.
std::string DescribeDelayRobustnessCell(const DelayRobustnessCell& cell);

/// The validated session of one cell (see the file comment). Throws config::ScenarioError prefixed by the cell.
session::SessionParams BuildDelayRobustnessCellParams(const config::Scenario& scenario, const DelayRobustnessGrid& grid,
                                                      const DelayRobustnessCell& cell);

}  // namespace nanoteleop::assembly
