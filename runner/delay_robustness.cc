#include "runner/delay_robustness.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "assembly/delay_robustness_setup.h"
#include "common/enum_names.h"
#include "runner/cell_grid.h"
#include "session/session.h"

namespace nanoteleop::runner {
namespace {

constexpr common::NameTable<DelayCellStatus, 5> kStatusNames = {{
    {DelayCellStatus::kStable, "stable"},
    {DelayCellStatus::kSaturated, "saturated"},
    {DelayCellStatus::kNoContact, "no_contact"},
    {DelayCellStatus::kUnstable, "unstable"},
    {DelayCellStatus::kDiverged, "diverged"},
}};

struct CellResult {
  assembly::DelayRobustnessCell cell;
  double loss_burst_length = 1.0;
  std::optional<double> felt_stiffness_N_per_m;
  DelayCellMetrics metrics;
  double min_energy_observed_J = 0.0;
  double final_energy_J = 0.0;
  double dissipated_energy_J = 0.0;
  double max_master_force_N = 0.0;
  double slave_amplitude_early_m = 0.0;
  double slave_amplitude_late_m = 0.0;
  std::optional<double> jump_in_time_s;
  std::uint64_t commands_lost = 0;
  std::uint64_t feedback_lost = 0;
  DelayCellStatus status = DelayCellStatus::kStable;
  double simulated_time_s = 0.0;
  std::optional<double> max_gap_m;

  bool bounded() const { return status == DelayCellStatus::kStable || status == DelayCellStatus::kSaturated; }
};


// Runs one cell; returns false when the stop flag interrupted it.
bool RunCell(const session::SessionParams& params, const assembly::DelayRobustnessGrid& grid,
             const RunOptions& options, double done_before, double cells, CellResult* result) {
  session::Session session(params);
  const std::uint64_t total = session.num_ticks_total();
  const double early_end_s = assembly::kDelayRobustnessHoldStart_s + grid.window_s;
  const double late_start_s = grid.cell_duration_s - grid.window_s;
  PositionWindowAmplitude hand_early, hand_late, slave_early, slave_late;
  DelayCellMetrics& m = result->metrics;
  while (!session.finished()) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) return false;
    const session::SessionSample& s = session.Step();
    result->max_gap_m = std::max(result->max_gap_m.value_or(s.gap_m), s.gap_m);
    if (!SessionSampleFinite(s)) {
      m.finite = false;
      break;
    }
    if (s.slave_status != 0) {
      m.slave_failed = true;
      break;
    }
    // The window of a tick is decided by its start, t_n = time_s − T.
    const double t = s.time_s - 1.0 / params.loop_rate_hz;
    if (t >= assembly::kDelayRobustnessHoldStart_s && t < early_end_s) {
      hand_early.Add(s.p_MH);
      slave_early.Add(s.p_ST);
    }
    if (t >= late_start_s) {
      hand_late.Add(s.p_MH);
      slave_late.Add(s.p_ST);
    }
    ReportCellProgress(options, done_before, cells, s.sequence, total);
  }
  const session::SessionSummary summary = session.summary();
  const std::array<double, 3>& energy = session.last_sample().energy_network_J;
  m.min_energy_J = summary.min_energy_network_J;
  result->min_energy_observed_J = summary.min_energy_observed_J;
  m.hand_amplitude_early_m = hand_early.amplitude();
  m.hand_amplitude_late_m = hand_late.amplitude();
  m.device_saturated_ticks = summary.device_saturated_ticks;
  m.contact = summary.jump_in_detected;
  m.contact_environment = result->cell.environment != assembly::DelayEnvironment::kFreeSpace;
  result->final_energy_J = energy[0] + energy[1] + energy[2];
  result->dissipated_energy_J = summary.dissipated_energy_J;
  result->max_master_force_N = summary.max_master_force_N;
  result->slave_amplitude_early_m = slave_early.amplitude();
  result->slave_amplitude_late_m = slave_late.amplitude();
  if (summary.jump_in_detected) result->jump_in_time_s = summary.jump_in_time_s;
  result->commands_lost = summary.commands_lost;
  result->feedback_lost = summary.feedback_lost;
  result->simulated_time_s = summary.simulated_time_s;
  result->status = CalcDelayCellStatus(
      m, DelayVerdictThresholds{grid.energy_tolerance_J, grid.amplitude_floor_m, grid.max_growth_ratio});
  return true;
}

// log.csv of a delay-robustness map (runner/delay_robustness.h): one row per cell.
constexpr LogColumn kCellColumns[] = {
    {"sequence", "", LogColumnKind::kInteger},
    {"environment", "", LogColumnKind::kText},
    {"method", "", LogColumnKind::kText},
    {"controlled", "", LogColumnKind::kInteger},
    {"delay_s", "s", LogColumnKind::kReal},
    {"loss_probability", "", LogColumnKind::kReal},
    {"loss_burst_length", "", LogColumnKind::kReal},
    {"felt_stiffness_N_per_m", "N/m", LogColumnKind::kOptionalReal},
    {"min_energy_network_J", "J", LogColumnKind::kReal},
    {"min_energy_observed_J", "J", LogColumnKind::kReal},
    {"final_energy_J", "J", LogColumnKind::kReal},
    {"dissipated_energy_J", "J", LogColumnKind::kReal},
    {"max_master_force_N", "N", LogColumnKind::kReal},
    {"hand_amplitude_early_m", "m", LogColumnKind::kReal},
    {"hand_amplitude_late_m", "m", LogColumnKind::kReal},
    {"slave_amplitude_early_m", "m", LogColumnKind::kReal},
    {"slave_amplitude_late_m", "m", LogColumnKind::kReal},
    {"amplitude_growth_ratio", "", LogColumnKind::kOptionalReal},
    {"device_saturated_ticks", "", LogColumnKind::kInteger},
    {"contact", "", LogColumnKind::kInteger},
    {"jump_in_time_s", "s", LogColumnKind::kOptionalReal},
    {"commands_lost", "", LogColumnKind::kInteger},
    {"feedback_lost", "", LogColumnKind::kInteger},
    {"status", "", LogColumnKind::kText},
    {"simulated_time_s", "s", LogColumnKind::kReal},
};

void AppendCellRow(RunLog& log, long sequence, const CellResult& c) {
  log.AppendRow()
      .Integer(sequence)
      .Text(assembly::DelayEnvironmentName(c.cell.environment))
      .Text(assembly::DelayRobustnessMethodName(c.cell.method))
      .Integer(assembly::IsControlled(c.cell.method) ? 1 : 0)
      .Real(c.cell.delay_s)
      .Real(c.cell.loss_probability)
      .Real(c.loss_burst_length)
      .Optional(c.felt_stiffness_N_per_m)
      .Real(c.metrics.min_energy_J)
      .Real(c.min_energy_observed_J)
      .Real(c.final_energy_J)
      .Real(c.dissipated_energy_J)
      .Real(c.max_master_force_N)
      .Real(c.metrics.hand_amplitude_early_m)
      .Real(c.metrics.hand_amplitude_late_m)
      .Real(c.slave_amplitude_early_m)
      .Real(c.slave_amplitude_late_m)
      .Optional(CalcAmplitudeGrowthRatio(c.metrics))
      .Integer(static_cast<long long>(c.metrics.device_saturated_ticks))
      .Integer(c.metrics.contact ? 1 : 0)
      .Optional(c.jump_in_time_s)
      .Integer(static_cast<long long>(c.commands_lost))
      .Integer(static_cast<long long>(c.feedback_lost))
      .Text(DelayCellStatusName(c.status))
      .Real(c.simulated_time_s);
}

// Every cell of the grid in run order (environment, method, delay, loss fastest).
std::vector<assembly::DelayRobustnessCell> Cells(const assembly::DelayRobustnessGrid& grid) {
  std::vector<assembly::DelayRobustnessCell> cells;
  for (const assembly::DelayEnvironment environment : grid.environments) {
    for (const assembly::DelayRobustnessMethod method : grid.methods) {
      for (const double delay : grid.delays_s) {
        for (const double loss : grid.loss_probabilities) cells.push_back({environment, method, delay, loss});
      }
    }
  }
  return cells;
}

}  // namespace

void PositionWindowAmplitude::Add(const std::array<double, 3>& p) noexcept {
  for (int i = 0; i < 3; ++i) {
    min_[i] = any_ ? std::min(min_[i], p[i]) : p[i];
    max_[i] = any_ ? std::max(max_[i], p[i]) : p[i];
  }
  any_ = true;
}

double PositionWindowAmplitude::amplitude() const noexcept {
  double a = 0.0;
  for (int i = 0; i < 3; ++i) a = std::max(a, 0.5 * (max_[i] - min_[i]));
  return a;
}

std::string_view DelayCellStatusName(DelayCellStatus status) noexcept { return common::NameOf(kStatusNames, status); }

std::optional<double> CalcAmplitudeGrowthRatio(const DelayCellMetrics& metrics) noexcept {
  if (!(metrics.hand_amplitude_early_m > 0.0)) return std::nullopt;
  return metrics.hand_amplitude_late_m / metrics.hand_amplitude_early_m;
}

DelayCellStatus CalcDelayCellStatus(const DelayCellMetrics& metrics, const DelayVerdictThresholds& thresholds) noexcept {
  if (!metrics.finite || metrics.slave_failed) return DelayCellStatus::kDiverged;
  const bool energy_deficit = metrics.min_energy_J < -thresholds.energy_tolerance_J;
  // An early amplitude of 0 with a late one beyond the floor is growth without bound.
  const std::optional<double> growth = CalcAmplitudeGrowthRatio(metrics);
  const bool oscillating = metrics.hand_amplitude_late_m > thresholds.amplitude_floor_m &&
                           (!growth || *growth > thresholds.max_growth_ratio);
  if (energy_deficit || oscillating) return DelayCellStatus::kUnstable;
  if (metrics.contact_environment && !metrics.contact) return DelayCellStatus::kNoContact;
  if (metrics.device_saturated_ticks > 0) return DelayCellStatus::kSaturated;
  return DelayCellStatus::kStable;
}

void ValidateDelayRobustness(const config::Scenario& scenario) {
  const assembly::DelayRobustnessGrid grid = assembly::BuildDelayRobustnessGrid(scenario);
  // Every cell's session is built (link, lever, script validated), none is run.
  for (const assembly::DelayRobustnessCell& cell : Cells(grid)) {
    const session::SessionParams params = assembly::BuildDelayRobustnessCellParams(scenario, grid, cell);
    try {
      session::Session probe(params);
    } catch (const common::ValidationError& error) {
      throw config::ScenarioError(assembly::DescribeDelayRobustnessCell(cell) + ": " + error.what());
    }
  }
}

RunResult RunDelayRobustnessExperiment(const config::Scenario& scenario, const RunOptions& options,
                                       nlohmann::json& summary) {
  const assembly::DelayRobustnessGrid grid = assembly::BuildDelayRobustnessGrid(scenario);
  const std::vector<assembly::DelayRobustnessCell> cells = Cells(grid);
  RunResult run;
  CellGridLog log(run, kCellColumns, options, scenario.GetInteger("logging.block_rows"), cells.size());
  std::vector<CellResult> results;
  for (const assembly::DelayRobustnessCell& cell : cells) {
    const session::SessionParams params = assembly::BuildDelayRobustnessCellParams(scenario, grid, cell);
    CellResult result;
    result.cell = cell;
    result.loss_burst_length = grid.loss_burst_length;
    if (cell.environment != assembly::DelayEnvironment::kFreeSpace) {
      result.felt_stiffness_N_per_m =
          params.scaling.scale_factors.ImpedanceScale().z() * params.slave.slave.cantilever.stiffness;
    }
    if (!RunCell(params, grid, options, static_cast<double>(results.size()), static_cast<double>(cells.size()),
                 &result)) {
      run.interrupted = true;
      break;
    }
    AppendCellRow(run.log, static_cast<long>(results.size()), result);
    log.CellDone(result.simulated_time_s, result.max_gap_m);
    results.push_back(result);
  }
  log.Finish();

  // The claim is judged on the delayed-channel methods of the grid; a grid without any judges its one-port cells.
  const bool has_delayed_channel =
      std::any_of(grid.methods.begin(), grid.methods.end(), [](assembly::DelayRobustnessMethod m) {
        return assembly::RoleOf(m) == assembly::DelayMethodRole::kDelayedChannel;
      });
  const auto judged = [&](assembly::DelayRobustnessMethod m) {
    const assembly::DelayMethodRole role = assembly::RoleOf(m);
    return has_delayed_channel ? role == assembly::DelayMethodRole::kDelayedChannel
                               : role == assembly::DelayMethodRole::kOnePort;
  };
  nlohmann::json judged_methods = nlohmann::json::array();
  for (const assembly::DelayRobustnessMethod m : grid.methods) {
    if (judged(m)) judged_methods.push_back(std::string(assembly::DelayRobustnessMethodName(m)));
  }
  long bounded = 0;
  long unstable_without_control = 0;
  bool bounded_with_control = true;
  nlohmann::json failures = nlohmann::json::array();
  std::map<assembly::DelayRobustnessMethod, std::map<DelayCellStatus, long>> counts;
  for (const CellResult& c : results) {
    ++counts[c.cell.method][c.status];
    bounded += c.bounded() ? 1 : 0;
    if (!assembly::IsControlled(c.cell.method)) {
      unstable_without_control +=
          c.status == DelayCellStatus::kUnstable || c.status == DelayCellStatus::kDiverged ? 1 : 0;
    } else if (!c.bounded()) {
      if (judged(c.cell.method)) bounded_with_control = false;
      failures.push_back({{"environment", assembly::DelayEnvironmentName(c.cell.environment)},
                          {"method", assembly::DelayRobustnessMethodName(c.cell.method)},
                          {"delay_s", c.cell.delay_s},
                          {"loss_probability", c.cell.loss_probability},
                          {"status", DelayCellStatusName(c.status)}});
    }
  }
  nlohmann::json methods = nlohmann::json::object();
  for (const assembly::DelayRobustnessMethod method : grid.methods) {
    nlohmann::json entry = {{"controlled", assembly::IsControlled(method)},
                            {"role", std::string(assembly::DelayMethodRoleName(assembly::RoleOf(method)))}};
    long cells_of_method = 0;
    for (const auto& [status, name] : kStatusNames) {
      const long n = counts[method][status];
      entry[std::string(name) + "_cells"] = n;
      cells_of_method += n;
    }
    entry["cells"] = cells_of_method;
    entry["all_bounded"] =
        counts[method][DelayCellStatus::kStable] + counts[method][DelayCellStatus::kSaturated] == cells_of_method;
    methods[std::string(assembly::DelayRobustnessMethodName(method))] = entry;
  }
  run.summary = {
      {"cells", static_cast<double>(results.size())},
      {"bounded_cells", static_cast<double>(bounded)},
      {"bounded_with_control", bounded_with_control ? 1.0 : 0.0},
      {"unstable_without_control_cells", static_cast<double>(unstable_without_control)},
  };
  summary["cells"] = results.size();
  summary["bounded_cells"] = bounded;
  summary["bounded_with_control"] = bounded_with_control;
  summary["bounded_with_control_methods"] = judged_methods;
  summary["unstable_without_control_cells"] = unstable_without_control;
  summary["failures"] = failures;
  summary["methods"] = methods;
  summary["delays_s"] = grid.delays_s;
  summary["loss_probabilities"] = grid.loss_probabilities;
  summary["loss_burst_length"] = grid.loss_burst_length;
  nlohmann::json environments = nlohmann::json::array();
  for (const assembly::DelayEnvironment environment : grid.environments) {
    environments.push_back(assembly::DelayEnvironmentName(environment));
  }
  summary["environments"] = environments;
  summary["energy_tolerance_J"] = grid.energy_tolerance_J;
  summary["window_s"] = grid.window_s;
  summary["max_growth_ratio"] = grid.max_growth_ratio;
  summary["amplitude_floor_m"] = grid.amplitude_floor_m;
  summary["cell_duration_s"] = grid.cell_duration_s;
  summary["energy_source"] = "energy_network";
  summary["simulated_time_s"] = log.simulated_time_s();
  return run;
}

}  // namespace nanoteleop::runner
