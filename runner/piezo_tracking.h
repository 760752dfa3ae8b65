#pragma once
/// experiment.kind = piezo_tracking: the z axis of the piezo stage (actuators/piezo_stage.h) tracks a triangle
/// wave between piezo_tracking.offset and offset + amplitude in three modes side by side — open loop (p/d_p),
/// inverse-compensated (fitted inverse Prandtl–Ishlinskii feed-forward, open loop) and closed loop (sensor + PI).
///
/// The command and the stages are assembly::BuildPiezoTrackingSetup's (assembly/piezo_tracking_setup.h): the z axis
/// is actuators::MakeDefaultZAxisParams() with the scenario's Bouc–Wen and creep keys (`identify piezo-bouc-wen` and
/// `piezo-creep` print them).
///
/// log.csv: sequence,time_s,command_m,open_loop_m,inverse_compensated_m,closed_loop_m,open_loop_voltage_V
/// (positions: stage z at the end of the tick, m; open_loop_voltage_V: the open-loop stage's voltage over the tick,
/// StageOutput::voltage.z(), so the log is a voltage–displacement record for `identify piezo-bouc-wen`).
/// Summary, over the last complete period (the first one starts from the virgin hysteresis state):
///   hysteresis_<mode>_percent_of_command  max over command levels of |x_ascending − x_descending| / amplitude · 100
///                               (the branches compared on 100 bins of the command, each bin's mean): the loop's
///                               widest vertical opening in % of the commanded peak-to-peak amplitude;
///   hysteresis_<mode>_percent   the same value under its original name (kept for existing readers);
///   hysteresis_<mode>_percent_of_stroke   the same opening in % of the output stroke max x − min x over the
///                               period — the conventional hysteresis figure (docs/models.md V14: 12.5 % of 8.2 µm);
///                               the two differ by stroke/amplitude (≈ 0.8 open loop, ≈ 1 closed loop);
///   tracking_rms_error_<mode>_m rms(x − p) over the period.

#include <atomic>
#include <functional>
#include <nlohmann/json_fwd.hpp>

#include "config/scenario.h"
#include "runner/derived_values.h"
#include "runner/runner.h"

namespace nanoteleop::runner {

/// Throws config::ScenarioError for inconsistent piezo_tracking.* / run.duration values.
void ValidatePiezoTracking(const config::Scenario& scenario);
/// run.duration = piezo_tracking.cycles / piezo_tracking.frequency.
void DescribePiezoTrackingValues(const config::Scenario& scenario, DerivedValueNotes& notes);
RunResult RunPiezoTrackingExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary);

}  // namespace nanoteleop::runner
