#pragma once
/// experiment.kind = stability_map (issue 5 item 5.6, docs/run.md, experiments/stability_map.md): the teleoperated
/// touch of runner/teleoperation.h, shortened to `stability_map.duration`, on every cell of
/// controller × position scale × force scale, each cell judged by the scaled passivity observer and compared with the
/// analytic bounds of assembly/architecture_models.h.
///
/// The grid and each cell's session are assembly/stability_map_setup.h's (the cell's scenario built by
/// assembly::BuildTeleoperationSetup, the touch script laid out with the cell's scales); each cell runs to the end.
/// Cells run in the order controller, then α_p, then α_f (fastest); `sequence` counts them.
///
/// Verdict of a cell (first that applies is its `reason`):
///   non_finite      a logged state or the observed energy became NaN/inf (the cell stops there);
///   slave_failure   the slave model failed (the cell stops there);
///   not_passive     min over ticks and axes of E_obs < −ε, ε = stability_map.passivity_tolerance (J, master scale)
///                   (decisive even if the device clipped: the observer uses the commanded force);
///   device_saturated passive, but the master device clipped its force in at least one tick (clipping opens the
///                   loop, so the cell is inconclusive; typically the force range α_f·F_adhesion > master.max_force,
///                   docs/models.md §9.5 step 2);
///   no_contact      the tip never reached the surface (nothing was tested);
///   (empty)         passive, in contact, nothing clipped.
/// stable = reason ∈ {empty, no_contact}. predicted_stable = the felt stiffness K of the cell's law
/// (teleop::CalcFeltStiffness of K' = α_f·α_p·k_e: K' itself, or the coupling K_c in series with it for
/// position_position and virtual_coupling) lies inside the coupled-stability interval of the cell's architecture;
/// colgate_schenkel_passive = K < 2(b_m − |B|)/T.
/// Compared cells = reason ∈ {empty, not_passive, slave_failure, non_finite}; agreement_with_analysis = the fraction
/// of compared cells with stable == predicted_stable (null when none).
///
/// log.csv: one row per cell, columns
///   sequence,controller,force_scale,position_scale,impedance_scale,felt_stiffness_N_per_m,passive,
///   min_energy_observed_J,first_deficit_time_s,max_master_force_N,device_saturated_ticks,contact,jump_in_time_s,
///   stable,reason,predicted_stable,coupled_max_felt_stiffness_N_per_m,coupled_max_impedance_scale,
///   colgate_schenkel_passive,colgate_schenkel_max_stiffness_N_per_m,colgate_schenkel_max_impedance_scale,
///   simulated_time_s
/// (…_max_impedance_scale: α_f·α_p where K reaches the bound; empty when it never does, or C–S <= 0)
/// (booleans 0/1; an empty field = absent). Rows are written in cell order, so the same scenario and seed give a
/// byte-identical log.csv.
/// summary.json: cells, passive_cells, stable_cells, compared_cells, saturated_cells, no_contact_cells,
/// agreement_with_analysis, agreement_with_analysis_by_controller (name → fraction), agreement_with_colgate_schenkel,
/// environment_stiffness_N_per_m, passivity_tolerance_J, cell_duration_s, force_scales, position_scales, and per controller (`controllers.<name>`): cells, passive_cells,
/// compared_cells, agreement_with_analysis, max_stable_impedance_scale, min_unstable_impedance_scale (over compared
/// cells; null when none), predicted_max_impedance_scale (as the log column; null when never reached),
/// colgate_schenkel_max_impedance_scale, predicted_max_felt_stiffness_N_per_m,
/// colgate_schenkel_max_stiffness_N_per_m.

#include <nlohmann/json_fwd.hpp>

#include "config/scenario.h"
#include "runner/runner.h"

namespace nanoteleop::runner {

/// Checks the grid and builds every cell's session without running it. Throws config::ScenarioError.
void ValidateStabilityMap(const config::Scenario& scenario);
RunResult RunStabilityMapExperiment(const config::Scenario& scenario, const RunOptions& options,
                                    nlohmann::json& summary);

}  // namespace nanoteleop::runner
