#pragma once
/// A finished run directory of `nanoteleop run` (docs/run.md: log.csv, summary.json, scenario.resolved.yaml) as
/// the frames and the scene of the browser view's scrub mode (`nanoteleop view DIR`, docs/live.md "Browser view").
///
/// log.csv is read with the one table reader (common/csv_table.h); each row becomes a live::LiveFrame whose
/// fields are the logged columns of the run's kind (runner/teleoperation.cc, runner/particle_pushing.cc,
/// runner/force_curve_experiment.cc name them; kFrameColumns in the .cc maps each name to its field), the others
/// zero. A log needs `time_s` and `gap_m`. The contact state of a frame is live::ClassifyContact's (as a live
/// session shows it) from the logged `contact_state` and `neck_formed` (a repulsive tip force where the log has no
/// `contact_state`), with the time since that contact began. The scene (tip radius, k_c, the particle and
/// the fixture polyline of a pushing run) and a session's z scales come from scenario.resolved.yaml through the
/// builders of assembly/, as the run used them; the title is summary.json's experiment_name (else the directory's
/// name).
///
/// Errors: common::IoError for a file that cannot be opened, common::ValidationError naming the file and the
/// column for a log that cannot be shown (no rows, a column missing), config::ScenarioError for the scenario.

#include <string>

#include "config/scenario.h"
#include "liveview/view_server.h"

namespace nanoteleop::liveview {

struct RunFrames {
  RecordedFrames recorded;
  SceneDescription scene;
};

/// Reads the run directory `dir`.
RunFrames ReadRunFrames(const std::string& dir);

/// The scene of a scenario as its builders resolve it (tip radius, k_c, a pushing run's particle and fixture), the
/// title empty: what a live session's view shows. Throws config::ScenarioError.
SceneDescription DescribeScene(const config::Scenario& scenario);

}  // namespace nanoteleop::liveview
