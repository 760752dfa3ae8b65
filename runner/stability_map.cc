#include "runner/stability_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "assembly/architecture_models.h"
#include "assembly/slave_setup.h"
#include "assembly/stability_map_setup.h"
#include "runner/cell_grid.h"

#include "session/session.h"

namespace nanoteleop::runner {

namespace {

struct CellPrediction {
  double felt_stiffness = 0.0;  // N/m, the law's (teleop/controller_two_port.h)
  bool stable = false;
  bool colgate_schenkel_passive = false;
  teleop::StabilityBounds bounds;
  std::optional<double> coupled_max_impedance_scale;           // α_f·α_p at the coupled bound; none: never reached
  std::optional<double> colgate_schenkel_max_impedance_scale;  // the same for C–S; none also when C–S <= 0
};

CellPrediction PredictCell(const config::Scenario& cell, double alpha_f, double alpha_p, double k_e) {
  const teleop::ControllerTwoPort architecture =
      teleop::MakeControllerTwoPort(assembly::BuildControllerTwoPortParams(cell, alpha_p, alpha_f));
  CellPrediction prediction;
  prediction.bounds = teleop::CalcStabilityBounds(assembly::BuildStabilityBoundsParams(cell), architecture);
  prediction.felt_stiffness = teleop::CalcFeltStiffness(architecture, alpha_f * alpha_p * k_e);
  const auto as_impedance_scale = [k_e](std::optional<double> scaled_stiffness) {
    return scaled_stiffness ? std::optional<double>(*scaled_stiffness / k_e) : std::nullopt;
  };
  prediction.coupled_max_impedance_scale =
      as_impedance_scale(teleop::CalcMaxScaledStiffness(architecture, prediction.bounds.coupled.upper));
  if (prediction.bounds.colgate_schenkel_max_stiffness > 0.0) {
    prediction.colgate_schenkel_max_impedance_scale = as_impedance_scale(
        teleop::CalcMaxScaledStiffness(architecture, prediction.bounds.colgate_schenkel_max_stiffness));
  }
  prediction.stable = prediction.felt_stiffness > prediction.bounds.coupled.lower &&
                      prediction.felt_stiffness < prediction.bounds.coupled.upper;
  prediction.colgate_schenkel_passive =
      prediction.felt_stiffness < prediction.bounds.colgate_schenkel_max_stiffness;
  return prediction;
}

double EnvironmentStiffness(const config::Scenario& scenario) {
  return assembly::CalcContactEnvironment(scenario, assembly::BuildSlaveSetup(scenario)).stiffness;
}

struct CellResult {
  std::string controller;
  double alpha_f = 0.0;
  double alpha_p = 0.0;
  CellPrediction prediction;
  bool passive = true;
  double min_energy_J = 0.0;
  std::optional<double> first_deficit_time_s;
  double max_master_force_N = 0.0;
  std::uint64_t saturated_ticks = 0;
  bool contact = false;
  std::optional<double> jump_in_time_s;
  std::optional<double> max_gap_m;  ///< largest tip–sample gap of the cell, m
  std::string reason;
  double simulated_time_s = 0.0;

  bool stable() const { return reason.empty() || reason == "no_contact"; }
  bool compared() const { return reason != "device_saturated" && reason != "no_contact"; }
};

// Runs one cell; returns false when the stop flag interrupted it (the result is then incomplete).
bool RunCell(const session::SessionParams& params, const RunOptions& options, double done_before, double cells,
             CellResult* result) {
  session::Session session(params);
  const std::uint64_t total = session.num_ticks_total();
  bool non_finite = false;
  bool slave_failed = false;
  while (!session.finished()) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) return false;
    const session::SessionSample& s = session.Step();
    result->max_gap_m = std::max(result->max_gap_m.value_or(s.gap_m), s.gap_m);
    if (!SessionSampleFinite(s)) {
      non_finite = true;
      break;
    }
    if (s.slave_status != 0) {
      slave_failed = true;
      break;
    }
    if (!result->first_deficit_time_s) {
      for (double energy : s.energy_observed_J) {
        if (energy < -params.passivity_tolerance_J) result->first_deficit_time_s = s.time_s;
      }
    }
    ReportCellProgress(options, done_before, cells, s.sequence, total);
  }
  const session::SessionSummary summary = session.summary();
  result->passive = summary.passive;
  result->min_energy_J = summary.min_energy_observed_J;
  result->max_master_force_N = summary.max_master_force_N;
  result->saturated_ticks = summary.device_saturated_ticks;
  result->contact = summary.jump_in_detected;
  if (summary.jump_in_detected) result->jump_in_time_s = summary.jump_in_time_s;
  result->simulated_time_s = summary.simulated_time_s;
  // A deficit is decisive even when the device clipped (the observer sees the commanded force, so clipping cannot
  // create one); a passive cell that clipped is inconclusive (clipping opens the loop).
  result->reason = non_finite                     ? "non_finite"
                   : slave_failed                 ? "slave_failure"
                   : !result->passive             ? "not_passive"
                   : result->saturated_ticks > 0  ? "device_saturated"
                   : !result->contact             ? "no_contact"
                                                  : "";
  return true;
}

// log.csv of a stability map (runner/stability_map.h): one row per cell.
constexpr LogColumn kCellColumns[] = {
    {"sequence", "", LogColumnKind::kInteger},
    {"controller", "", LogColumnKind::kText},
    {"force_scale", "", LogColumnKind::kReal},
    {"position_scale", "", LogColumnKind::kReal},
    {"impedance_scale", "", LogColumnKind::kReal},
    {"felt_stiffness_N_per_m", "N/m", LogColumnKind::kReal},
    {"passive", "", LogColumnKind::kInteger},
    {"min_energy_observed_J", "J", LogColumnKind::kReal},
    {"first_deficit_time_s", "s", LogColumnKind::kOptionalReal},
    {"max_master_force_N", "N", LogColumnKind::kReal},
    {"device_saturated_ticks", "", LogColumnKind::kInteger},
    {"contact", "", LogColumnKind::kInteger},
    {"jump_in_time_s", "s", LogColumnKind::kOptionalReal},
    {"stable", "", LogColumnKind::kInteger},
    {"reason", "", LogColumnKind::kText},
    {"predicted_stable", "", LogColumnKind::kInteger},
    {"coupled_max_felt_stiffness_N_per_m", "N/m", LogColumnKind::kReal},
    {"coupled_max_impedance_scale", "", LogColumnKind::kOptionalReal},
    {"colgate_schenkel_passive", "", LogColumnKind::kInteger},
    {"colgate_schenkel_max_stiffness_N_per_m", "N/m", LogColumnKind::kReal},
    {"colgate_schenkel_max_impedance_scale", "", LogColumnKind::kOptionalReal},
    {"simulated_time_s", "s", LogColumnKind::kReal},
};

void AppendCellRow(RunLog& log, long sequence, const CellResult& c) {
  log.AppendRow()
      .Integer(sequence)
      .Text(c.controller)
      .Real(c.alpha_f)
      .Real(c.alpha_p)
      .Real(c.alpha_f * c.alpha_p)
      .Real(c.prediction.felt_stiffness)
      .Integer(c.passive ? 1 : 0)
      .Real(c.min_energy_J)
      .Optional(c.first_deficit_time_s)
      .Real(c.max_master_force_N)
      .Integer(static_cast<long long>(c.saturated_ticks))
      .Integer(c.contact ? 1 : 0)
      .Optional(c.jump_in_time_s)
      .Integer(c.stable() ? 1 : 0)
      .Text(c.reason)
      .Integer(c.prediction.stable ? 1 : 0)
      .Real(c.prediction.bounds.coupled.upper)
      .Optional(c.prediction.coupled_max_impedance_scale)
      .Integer(c.prediction.colgate_schenkel_passive ? 1 : 0)
      .Real(c.prediction.bounds.colgate_schenkel_max_stiffness)
      .Optional(c.prediction.colgate_schenkel_max_impedance_scale)
      .Real(c.simulated_time_s);
}

nlohmann::json OptionalJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::optional<double> Fraction(long numerator, long denominator) {
  return denominator > 0 ? std::optional<double>(static_cast<double>(numerator) / static_cast<double>(denominator))
                         : std::nullopt;
}

}  // namespace

void ValidateStabilityMap(const config::Scenario& scenario) {
  const assembly::StabilityMapGrid grid = assembly::BuildStabilityMapGrid(scenario);
  // Every cell's session is built (controller validated with its scales, slave equilibrium found), none is run.
  for (const std::string& controller : grid.controllers) {
    for (double alpha_p : grid.position_scales) {
      for (double alpha_f : grid.force_scales) {
        const config::Scenario cell =
            assembly::MakeStabilityMapCellScenario(scenario, controller, alpha_f, alpha_p, grid.cell_duration_s);
        const session::SessionParams params = assembly::BuildStabilityMapCellParams(cell, grid);
        scenario.AdoptReadsOf(cell);
        try {
          session::Session probe(params);
        } catch (const common::ValidationError& error) {
          throw config::ScenarioError(assembly::DescribeStabilityMapCell(controller, alpha_f, alpha_p) + ": " +
                                      error.what());
        }
      }
    }
  }
  try {
    EnvironmentStiffness(scenario);
  } catch (const config::ScenarioError&) {
    throw;
  } catch (const common::ValidationError& error) {
    throw config::ScenarioError(std::string("stability_map: the contact environment: ") + error.what());
  }
}

RunResult RunStabilityMapExperiment(const config::Scenario& scenario, const RunOptions& options,
                                    nlohmann::json& summary) {
  const assembly::StabilityMapGrid grid = assembly::BuildStabilityMapGrid(scenario);
  const double k_e = EnvironmentStiffness(scenario);
  const double cells =
      static_cast<double>(grid.controllers.size() * grid.force_scales.size() * grid.position_scales.size());
  RunResult run;
  CellGridLog log(run, kCellColumns, options, scenario.GetInteger("logging.block_rows"),
                  static_cast<std::size_t>(cells));
  std::vector<CellResult> results;
  for (const std::string& controller : grid.controllers) {
    for (double alpha_p : grid.position_scales) {
      for (double alpha_f : grid.force_scales) {
        if (run.interrupted) break;
        const config::Scenario cell =
            assembly::MakeStabilityMapCellScenario(scenario, controller, alpha_f, alpha_p, grid.cell_duration_s);
        CellResult result;
        result.controller = controller;
        result.alpha_f = alpha_f;
        result.alpha_p = alpha_p;
        result.prediction = PredictCell(cell, alpha_f, alpha_p, k_e);
        if (!RunCell(assembly::BuildStabilityMapCellParams(cell, grid), options, static_cast<double>(results.size()),
                     cells, &result)) {
          run.interrupted = true;
          break;
        }
        AppendCellRow(run.log, static_cast<long>(results.size()), result);
        log.CellDone(result.simulated_time_s, result.max_gap_m);
        results.push_back(result);
      }
    }
  }
  log.Finish();

  struct Counts {
    long cells = 0, passive = 0, stable = 0, compared = 0, agree = 0, agree_colgate = 0, saturated = 0, no_contact = 0;
    std::optional<double> max_stable, min_unstable;
  };
  Counts total;
  std::map<std::string, Counts> per_controller;
  for (const CellResult& c : results) {
    for (Counts* counts : {&total, &per_controller[c.controller]}) {
      ++counts->cells;
      counts->passive += c.passive ? 1 : 0;
      counts->stable += c.stable() ? 1 : 0;
      counts->saturated += c.reason == "device_saturated" ? 1 : 0;
      counts->no_contact += c.reason == "no_contact" ? 1 : 0;
      if (!c.compared()) continue;
      ++counts->compared;
      counts->agree += c.stable() == c.prediction.stable ? 1 : 0;
      counts->agree_colgate += c.stable() == c.prediction.colgate_schenkel_passive ? 1 : 0;
      const double scale = c.alpha_f * c.alpha_p;
      if (c.stable()) {
        counts->max_stable = std::max(counts->max_stable.value_or(scale), scale);
      } else {
        counts->min_unstable = std::min(counts->min_unstable.value_or(scale), scale);
      }
    }
  }

  const std::optional<double> agreement = Fraction(total.agree, total.compared);
  run.summary = {
      {"cells", static_cast<double>(total.cells)},
      {"passive_cells", static_cast<double>(total.passive)},
      {"stable_cells", static_cast<double>(total.stable)},
      {"compared_cells", static_cast<double>(total.compared)},
      {"agreement_with_analysis", agreement},
  };
  summary["cells"] = total.cells;
  summary["passive_cells"] = total.passive;
  summary["stable_cells"] = total.stable;
  summary["compared_cells"] = total.compared;
  summary["agreement_with_analysis"] = OptionalJson(agreement);
  summary["saturated_cells"] = total.saturated;
  summary["no_contact_cells"] = total.no_contact;
  summary["agreement_with_colgate_schenkel"] = OptionalJson(Fraction(total.agree_colgate, total.compared));
  summary["environment_stiffness_N_per_m"] = k_e;
  summary["passivity_tolerance_J"] = grid.passivity_tolerance_J;
  summary["cell_duration_s"] = grid.cell_duration_s;
  summary["force_scales"] = grid.force_scales;
  summary["position_scales"] = grid.position_scales;
  summary["simulated_time_s"] = log.simulated_time_s();
  nlohmann::json controllers = nlohmann::json::object();
  nlohmann::json agreement_by_controller = nlohmann::json::object();
  for (const std::string& name : grid.controllers) {
    const Counts& counts = per_controller[name];
    // The bounds do not depend on the scales; any cell's scenario gives them.
    const config::Scenario cell = assembly::MakeStabilityMapCellScenario(
        scenario, name, grid.force_scales.front(), grid.position_scales.front(), grid.cell_duration_s);
    const CellPrediction prediction = PredictCell(cell, grid.force_scales.front(), grid.position_scales.front(), k_e);
    agreement_by_controller[name] = OptionalJson(Fraction(counts.agree, counts.compared));
    controllers[name] = {
        {"cells", counts.cells},
        {"passive_cells", counts.passive},
        {"compared_cells", counts.compared},
        {"agreement_with_analysis", OptionalJson(Fraction(counts.agree, counts.compared))},
        {"max_stable_impedance_scale", OptionalJson(counts.max_stable)},
        {"min_unstable_impedance_scale", OptionalJson(counts.min_unstable)},
        {"predicted_max_impedance_scale", OptionalJson(prediction.coupled_max_impedance_scale)},
        {"predicted_max_felt_stiffness_N_per_m", prediction.bounds.coupled.upper},
        {"colgate_schenkel_max_impedance_scale", OptionalJson(prediction.colgate_schenkel_max_impedance_scale)},
        {"colgate_schenkel_max_stiffness_N_per_m", prediction.bounds.colgate_schenkel_max_stiffness},
    };
  }
  summary["agreement_with_analysis_by_controller"] = agreement_by_controller;
  summary["controllers"] = controllers;
  return run;
}

}  // namespace nanoteleop::runner
