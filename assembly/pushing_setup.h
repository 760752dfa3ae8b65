#pragma once
/// Scenario → the particle-pushing session (experiment.kind = particle_pushing, runner/particle_pushing.h): the
/// closed loop of assembly/teleoperation_setup.h (BuildClosedLoopParams, without the touch script) with the particle
/// plant (contact/particle_pushing.h from particle.*, pushing.*, the tip, substrate and capillary keys), the
/// operator's pushing script and the path-guidance fixture (pushing.fixture*).
///
/// The operator script (slave coordinates, mapped to the handle by α_p): for each path segment v_i → v_{i+1}
/// (direction d_i) the tip goes behind the particle to v_i − d_i·(ρ_c + margin), then pushes to
/// v_{i+1} − d_i·(ρ_c − F_c/k_lat) (where the particle, trailing the tip by ρ_c − F_c/k_lat, reaches v_{i+1}),
/// leaning on by the felt push: + d_i·α_p·α_f·F_c/k_hand (k_hand = (k_a + K_p)/(1 + C/λ), the operator's static
/// stiffness), and missing the line sideways by `pushing.operator_deviation` at mid-stroke (alternating sides), then
/// holding 0.4 s while the hand settles.
/// Between strokes the tip backs off by the margin and circles the particle at ≥ ρ_c + margin (waypoints at most
/// 45° apart) to behind it for the next direction. ρ_c and F_c are the model's values at `pushing.tip_height`.
/// The fixture polyline is this path without the deviation, at the stage height of the push.
///

#include <vector>

#include <Eigen/Core>

#include "assembly/slave_setup.h"
#include "config/scenario.h"
#include "contact/particle_pushing.h"
#include "session/session_params.h"

namespace nanoteleop::assembly {

/// One move of the tip plan (slave plane), with the path segment it serves and whether it is a pushing stroke.
struct PlanMove {
  Eigen::Vector2d target;     ///< intended tip position (with deviation and lean), m
  Eigen::Vector2d fixture;    ///< the same without the deviation, m
  double duration = 0.0;      ///< s
  int segment = -1;
  bool stroke = false;
  bool fixture_vertex = true;  ///< a corner of the fixture polyline (the mid-stroke point is not)
  bool hold = false;           ///< stay at the previous target (the hand settles against the felt push)
};

/// The tip's plan in the sample plane: the particle path, the start and the moves (held at both ends).
struct PushingPlan {
  std::vector<Eigen::Vector2d> particle_path;
  Eigen::Vector2d tip_start = Eigen::Vector2d::Zero();
  std::vector<PlanMove> moves;
  double hold_start_s = 0.3;
  double hold_end_s = 0.3;
};

/// The particle-pushing session of a scenario and what it resolved.
struct PushingSetup {
  SlaveSetup slave;                           ///< the slave plant with its derived values
  session::SessionParams params;              ///< validated; the particle plant and fixture enabled
  contact::ParticlePushingParams model;       ///< the particle plant
  contact::PushingThresholds thresholds;      ///< at pushing.tip_height
  PushingPlan plan;
  std::vector<int> move_segment;              ///< path segment of each intention segment (−1 after the last)
  std::vector<Eigen::Vector2d> fixture_line;  ///< the fixture polyline, m (sample plane)
  double stage_height = 0.0;                  ///< stage z of the push, m
  double duration_s = 0.0;                    ///< the run's duration, s: run.duration, or auto = the script's length
};

/// The vertices of `pushing.path` (m, sample plane). Throws config::ScenarioError naming the key.
std::vector<Eigen::Vector2d> ParsePushingPath(const config::Scenario& scenario);

/// Throws config::ScenarioError naming the key, or the scenario file and the parameter's own rule.
PushingSetup BuildPushingSetup(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
