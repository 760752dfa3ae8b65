#pragma once
/// Scenario → the piezo_tracking experiment (runner/piezo_tracking.h): the triangle-wave command (piezo_tracking.*,
/// run.duration) and the three z stages it drives — open loop, inverse-compensated and closed loop — on the z axis
/// actuators::MakeDefaultZAxisParams() with the scenario's Bouc–Wen and creep keys (piezo.z.piezo_coefficient,
/// bouc_wen_a, bouc_wen_b, bouc_wen_gamma, creep_factor, creep_reference_time, SI).
///
/// Refused (config::ScenarioError naming the key): offset + amplitude beyond the stage range; a time step above
/// 1/(2·kPiezoTrackingCommandBins·frequency); a duration shorter than one period or of more than 1e8 ticks; an
/// open-loop voltage (offset + amplitude)/d_p above the stage's voltage_max; a stage validation error (named on the
/// piezo.z.* key it is about).

#include <vector>

#include "actuators/piezo_stage.h"
#include "config/scenario.h"

namespace nanoteleop::assembly {

/// Command bins per branch over which the experiment compares the ascending and descending outputs.
inline constexpr int kPiezoTrackingCommandBins = 100;

/// The piezo_tracking experiment of a scenario, with the values it resolved.
struct PiezoTrackingSetup {
  double offset = 0.0;     ///< lowest command, m
  double amplitude = 0.0;  ///< peak-to-peak command, m
  double frequency = 0.0;  ///< triangle-wave frequency, Hz
  double time_step = 0.0;  ///< stage tick, s
  double duration_s = 0.0; ///< run.duration, or auto = piezo_tracking.cycles periods, s
  long ticks = 0;          ///< round(duration_s / time_step)
  actuators::PiezoAxisParams z_axis;       ///< the scenario's z axis (mode and feed-forward set per stage)
  std::vector<actuators::PiezoStage> stages;  ///< open loop, inverse-compensated, closed loop (validated)
};

/// The z axis of the piezo_tracking stages (mode and feed-forward are set per stage). Not validated.
actuators::PiezoAxisParams BuildPiezoZAxisParams(const config::Scenario& scenario);

/// Throws config::ScenarioError (see the file comment).
PiezoTrackingSetup BuildPiezoTrackingSetup(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
