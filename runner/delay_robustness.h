#pragma once
/// experiment.kind = delay_robustness (issue 13 item 4, docs/run.md, experiments/delay_robustness.md): the session of
/// runner/teleoperation.h over the emulated link (teleop/link_emulator.h), on every cell of environment × passivity
/// method × one-way delay × loss probability (bursty), each cell judged bounded or not by its energy and by the
/// oscillation of the hand in the final hold. The grid and each cell's session are assembly/delay_robustness_setup.h's;
/// cells run one after the other in the order environment, method, delay, loss (fastest), in memory (no file per cell).
///
/// Per cell, from every tick of its session:
///   energy  E(n) = the true network energy E_net per axis (SessionSample::energy_network_J, docs/models.md §10.6):
///           what the whole delayed network between the handle and the environment has absorbed, from both ports'
///           local values of the same tick; min_energy_network_J = its minimum over ticks and axes, final_energy_J
///           = Σ over axes at the end; min_energy_observed_J = the same minimum of the master's observed energy
///           E_obs (which on a delayed link uses the slave values as received), for comparison;
///   amplitudes in the final hold (from 2.5 s the intention is constant, assembly/delay_robustness_setup.h): the
///           early window [2.5 s, 2.5 s + W) and the late window [D − W, D), W = delay_robustness.window, D =
///           delay_robustness.duration; the amplitude of a window is half the peak-to-peak of the position, the
///           largest over the axes (hand p_MH in M, stage p_ST in S); amplitude_growth_ratio = late/early of the hand
///           (empty when the early amplitude is 0).
/// Status, first that applies:
///   diverged    a logged state or the energy became NaN/inf, or the slave model failed (the cell stops there);
///   unstable    min_energy_network_J < −ε (ε = delay_robustness.energy_tolerance: the network produced more than ε), or
///               the hand's late amplitude > delay_robustness.amplitude_floor with amplitude_growth_ratio >
///               delay_robustness.max_growth_ratio (an oscillation that grows or does not die out while the
///               operator holds still);
///   no_contact  a contact environment whose tip never reached the sample (nothing was tested);
///   saturated   bounded, but the master device clipped its force in at least one tick;
///   stable      bounded, nothing clipped.
/// bounded = status ∈ {stable, saturated}.
///
/// log.csv: one row per cell, columns
///   sequence,environment,method,controlled,delay_s,loss_probability,loss_burst_length,felt_stiffness_N_per_m,
///   min_energy_network_J,min_energy_observed_J,final_energy_J,dissipated_energy_J,max_master_force_N,hand_amplitude_early_m,
///   hand_amplitude_late_m,slave_amplitude_early_m,slave_amplitude_late_m,amplitude_growth_ratio,
///   device_saturated_ticks,contact,jump_in_time_s,commands_lost,feedback_lost,status,simulated_time_s
/// (felt_stiffness = α_f·α_p·k_c of the cell's lever, empty in free space; booleans 0/1; an empty field = absent).
/// summary.json: cells, bounded_cells, bounded_with_control (every cell of every delayed-channel method of the grid
/// bounded — two_port, wave_variables; a grid with neither judges one_port), bounded_with_control_methods (the
/// methods it judged), unstable_without_control_cells (cells without passivity control — observer, local_model —
/// unstable or diverged), failures (the cells of every controlled method not bounded, one_port included:
/// environment, method, delay_s, loss_probability, status), methods.<name> (cells, controlled, role: none |
/// one_port_baseline | delayed_channel (assembly::DelayMethodRole), all_bounded, and <status>_cells
/// for each status), delays_s, loss_probabilities, loss_burst_length, environments, energy_tolerance_J, window_s,
/// max_growth_ratio, amplitude_floor_m, cell_duration_s, energy_source ("energy_network"), simulated_time_s.

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "config/scenario.h"
#include "runner/runner.h"

namespace nanoteleop::runner {

/// The amplitude of a position over a window: half its peak-to-peak, the largest over the axes (0 before any Add).
class PositionWindowAmplitude {
 public:
  void Add(const std::array<double, 3>& p) noexcept;
  double amplitude() const noexcept;

 private:
  std::array<double, 3> min_{};
  std::array<double, 3> max_{};
  bool any_ = false;
};

/// What a cell's verdict reads (the metrics above), and the thresholds it applies.
struct DelayCellMetrics {
  bool finite = true;
  bool slave_failed = false;
  bool contact_environment = false;
  bool contact = false;
  double min_energy_J = 0.0;  ///< min over ticks and axes of E_net, J
  double hand_amplitude_early_m = 0.0;
  double hand_amplitude_late_m = 0.0;
  std::uint64_t device_saturated_ticks = 0;
};
struct DelayVerdictThresholds {
  double energy_tolerance_J = 0.0;
  double amplitude_floor_m = 0.0;
  double max_growth_ratio = 0.0;
};

enum class DelayCellStatus { kStable, kSaturated, kNoContact, kUnstable, kDiverged };
/// "stable", "saturated", "no_contact", "unstable", "diverged".
std::string_view DelayCellStatusName(DelayCellStatus status) noexcept;
/// The status rule of the file comment.
DelayCellStatus CalcDelayCellStatus(const DelayCellMetrics& metrics, const DelayVerdictThresholds& thresholds) noexcept;
/// late/early, nullopt when early is 0.
std::optional<double> CalcAmplitudeGrowthRatio(const DelayCellMetrics& metrics) noexcept;

/// Checks the grid and builds every cell's session without running it. Throws config::ScenarioError.
void ValidateDelayRobustness(const config::Scenario& scenario);
RunResult RunDelayRobustnessExperiment(const config::Scenario& scenario, const RunOptions& options,
                                       nlohmann::json& summary);

}  // namespace nanoteleop::runner
