#pragma once
/// experiment.kind = force_curve: AFM force spectroscopy on the slave plant (simulation/force_curve.h) — approach,
/// jump-in, contact, retraction, pull-off, with the scenario's tip, sample, interaction, cantilever, piezo and
/// slave model. run.duration must stay auto (the ramps set it).
///
/// log.csv: sequence,time_s,piezo_position_m,deflection_m,gap_m,force_N,tip_sample_force_N,segment.
/// Summary (docs/force-curve.md): jump_in_piezo_position_m, jump_in_gap_m, jump_in_force_N, pull_off_force_N,
/// pull_off_piezo_position_m, adhesion_energy_J, max_indentation_m, pull_off_status, pull_off_branch_end,
/// trigger_reached, simulated_time_s, model, cantilever_stiffness_N_per_m, cantilever_resonance_frequency_Hz,
/// samples.

#include <nlohmann/json_fwd.hpp>

#include "config/scenario.h"
#include "runner/derived_values.h"
#include "runner/runner.h"

namespace nanoteleop::runner {

void ValidateForceCurve(const config::Scenario& scenario);
RunResult RunForceCurveExperiment(const config::Scenario& scenario, const RunOptions& options,
                                  nlohmann::json& summary);
void DescribeForceCurveValues(const config::Scenario& scenario, DerivedValueNotes& notes);

}  // namespace nanoteleop::runner
