#pragma once
/// Scenario → the cells of the stability map (experiment.kind = stability_map, runner/stability_map.h): the grid of
/// the stability_map.* keys and, per cell (c, α_p, α_f), the scenario with controller.architecture = c,
/// scaling.force = α_f, scaling.position = α_p, scaling.position_lateral = α_p·(the scenario's lateral/z ratio) and
/// run.duration = stability_map.duration, whose session BuildTeleoperationSetup builds (the touch script laid out
/// with the cell's scales) with the map's passivity tolerance.
/// Grid: stability_map.controllers in the order given; α_p and α_f log-spaced, v_k = min·(max/min)^(k/(n−1))
/// (n = 1: the min only).

#include <string>
#include <vector>

#include "config/scenario.h"
#include "session/session_params.h"

namespace nanoteleop::assembly {

/// The grid of the stability_map.* keys.
struct StabilityMapGrid {
  std::vector<std::string> controllers;
  std::vector<double> force_scales;     ///< α_f, ascending
  std::vector<double> position_scales;  ///< α_p along z, ascending
  double cell_duration_s = 0.0;
  double passivity_tolerance_J = 0.0;
};

/// Throws config::ScenarioError naming the key (also for a run.duration other than auto: the cells' duration is
/// stability_map.duration).
StabilityMapGrid BuildStabilityMapGrid(const config::Scenario& scenario);

/// The scenario of one cell: every key of the map's scenario, with the cell's controller, scales and duration.
config::Scenario MakeStabilityMapCellScenario(const config::Scenario& scenario, const std::string& controller,
                                              double alpha_f, double alpha_p, double duration_s);

/// "stability_map cell <controller>, α_f = <α_f>, α_p = <α_p>" (17 digits), the prefix of a cell's refusal.
std::string DescribeStabilityMapCell(const std::string& controller, double alpha_f, double alpha_p);

/// The session of a cell's scenario (BuildTeleoperationSetup) with the grid's passivity tolerance. Throws
/// config::ScenarioError.
session::SessionParams BuildStabilityMapCellParams(const config::Scenario& cell, const StabilityMapGrid& grid);

}  // namespace nanoteleop::assembly
