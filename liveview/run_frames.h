#pragma once
/// A finished run directory of `nanoteleop run` (docs/run.md: log.csv, summary.json, scenario.resolved.yaml) as
/// the frames and the scene of the browser view's scrub mode (`nanoteleop view DIR`, docs/live.md "Browser view").
///
/// log.csv is read with the one table reader (common/csv_table.h); each row becomes a live::LiveFrame whose
/// fields are the logged columns of the run's kind (runner/teleoperation.cc, runner/particle_pushing.cc,
/// runner/force_curve_experiment.cc name them; kFrameColumns in the .cc maps each name to its field), the others
/// zero. A log needs `time_s` and `gap_m`. The contact state is derived from the logged flags and force:
/// contact when `contact_state` (or a repulsive tip force without it) says so, jumped for the first
/// kJumpedHold_s after a row that enters contact, attractive out of contact when the tip force pulls harder than
/// kAttractiveFraction of the run's strongest pull out of contact (the one just before the jump), else free. The scene (tip radius, k_c, the particle and
/// the fixture polyline of a pushing run) and the scales come from scenario.resolved.yaml through assembly/, as
/// the run used them; the title is experiment.name.
///
/// Errors: common::IoError for a file that cannot be opened, common::ValidationError naming the file and the
/// column for a log that cannot be shown (no rows, a column missing), config::ScenarioError for the scenario.

#include <string>

#include "liveview/view_server.h"

namespace nanoteleop::liveview {

/// How long after entering contact a frame says "jumped", s.
inline constexpr double kJumpedHold_s = 0.2;
/// A pull out of contact larger than this fraction of the run's strongest one is "attractive".
inline constexpr double kAttractiveFraction = 0.1;

struct RunFrames {
  RecordedFrames recorded;
  SceneDescription scene;
};

/// Reads the run directory `dir`.
RunFrames ReadRunFrames(const std::string& dir);

}  // namespace nanoteleop::liveview
