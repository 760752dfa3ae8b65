#pragma once
/// Scenario → the inputs of teleop::AnalyzeController (teleop/controller_analysis.h), the one builder behind
/// `nanoteleop analyze` (docs/analyze.md).
///
/// Keys used: those of assembly/architecture_models.h (controller, master, operator, loop.rate, piezo.z lag,
/// analysis.contact_load and the slave), scaling.position, scaling.force, analysis.band_min, analysis.band_max,
/// master.control_mode, master.force_gain, master.coulomb_friction, master.encoder_resolution.

#include "assembly/architecture_models.h"
#include "config/scenario.h"
#include "teleop/controller_analysis.h"

namespace nanoteleop::assembly {

struct ControllerAnalysisSetup {
  teleop::ControllerAnalysisParams params;
  ContactEnvironment environment;  ///< the environment k_e comes from (for the report)
};

/// Throws config::ScenarioError naming the key: analysis.band_max at or below analysis.band_min or at or above the
/// Nyquist frequency loop.rate/2, analysis.contact_load at or below the pull-off force.
ControllerAnalysisSetup BuildControllerAnalysisSetup(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
