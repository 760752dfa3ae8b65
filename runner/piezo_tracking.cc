#include "runner/piezo_tracking.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "actuators/piezo_stage.h"
#include "assembly/piezo_tracking_setup.h"
#include "common/validation.h"
#include "runner/log_writer.h"

namespace nanoteleop::runner {
namespace {

constexpr int kBins = assembly::kPiezoTrackingCommandBins;
constexpr const char* kModes[] = {"open_loop", "inverse_compensated", "closed_loop"};

}  // namespace

void ValidatePiezoTracking(const config::Scenario& scenario) { (void)assembly::BuildPiezoTrackingSetup(scenario); }

RunResult RunPiezoTrackingExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary) {
  const assembly::PiezoTrackingSetup setup = assembly::BuildPiezoTrackingSetup(scenario);
  const std::vector<actuators::PiezoStage>& stages = setup.stages;
  std::array<actuators::PiezoStageState, 3> states{};
  const long every = scenario.GetInteger("logging.every");
  static constexpr LogColumn kTrackingColumns[] = {
      {"sequence", "", LogColumnKind::kInteger},      {"time_s", "s", LogColumnKind::kReal},
      {"command_m", "m", LogColumnKind::kReal},       {"open_loop_m", "m", LogColumnKind::kReal},
      {"inverse_compensated_m", "m", LogColumnKind::kReal}, {"closed_loop_m", "m", LogColumnKind::kReal},
      {"open_loop_voltage_V", "V", LogColumnKind::kReal},
  };
  RunResult run;
  run.log = RunLog(kTrackingColumns);
  LogWriter log(run.log, options, scenario.GetInteger("logging.block_rows"),
                static_cast<std::size_t>(setup.ticks / every) + 1);

  const double period = 1.0 / setup.frequency;
  const long period_ticks = std::lround(period / setup.time_step);
  const long last_period_start = (setup.ticks / period_ticks - 1) * period_ticks;  // last complete period
  // Per mode, per branch (0 ascending, 1 descending), per bin: sum and count of x.
  std::array<std::array<std::array<double, kBins>, 2>, 3> sum{};
  std::array<std::array<std::array<long, kBins>, 2>, 3> count{};
  std::array<double, 3> squared_error{};
  std::array<double, 3> lowest_output{}, highest_output{};
  lowest_output.fill(std::numeric_limits<double>::infinity());
  highest_output.fill(-std::numeric_limits<double>::infinity());
  long error_samples = 0;

  const auto wall_start = std::chrono::steady_clock::now();
  long tick = 0;
  for (; tick < setup.ticks; ++tick) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      run.interrupted = true;
      break;
    }
    const double t = static_cast<double>(tick + 1) * setup.time_step;  // outputs are at the end of the tick
    const double phase = std::fmod(t * setup.frequency, 1.0);
    const double shape = phase < 0.5 ? 2 * phase : 2 - 2 * phase;  // 0 → 1 → 0
    actuators::StageCommand command;
    command.position.z() = setup.offset + setup.amplitude * shape;
    std::array<double, 3> x{};
    double open_loop_voltage = 0.0;
    for (int mode = 0; mode < 3; ++mode) {
      actuators::StageOutput output;
      stages[static_cast<std::size_t>(mode)].Step(command, &states[static_cast<std::size_t>(mode)], &output);
      x[static_cast<std::size_t>(mode)] = output.position.z();
      if (mode == 0) open_loop_voltage = output.voltage.z();
    }
    if (tick % every == 0) {
      run.log.AppendRow().Integer(tick).Real(t).Real(command.position.z()).Real(x[0]).Real(x[1]).Real(x[2]).Real(
          open_loop_voltage);
      log.RowAppended();
    }
    if (tick >= last_period_start && tick < last_period_start + period_ticks) {
      const int branch = phase < 0.5 ? 0 : 1;
      const int bin = std::clamp(static_cast<int>(shape * kBins), 0, kBins - 1);
      for (std::size_t m = 0; m < 3; ++m) {
        sum[m][static_cast<std::size_t>(branch)][static_cast<std::size_t>(bin)] += x[m];
        ++count[m][static_cast<std::size_t>(branch)][static_cast<std::size_t>(bin)];
        squared_error[m] += (x[m] - command.position.z()) * (x[m] - command.position.z());
        lowest_output[m] = std::min(lowest_output[m], x[m]);
        highest_output[m] = std::max(highest_output[m], x[m]);
      }
      ++error_samples;
    }
    if (options.progress) options.progress(static_cast<double>(tick + 1) / static_cast<double>(setup.ticks));
  }
  log.Finish();
  run.rows = log.rows();
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double simulated = static_cast<double>(tick) * setup.time_step;
  run.real_time_factor = run.wall_time_s > 0 ? simulated / run.wall_time_s : 0.0;

  const bool have_period = !run.interrupted && error_samples == period_ticks;
  for (std::size_t m = 0; m < 3; ++m) {
    std::optional<double> of_command, of_stroke, rms;
    if (have_period) {
      double width = 0.0;
      for (std::size_t b = 0; b < kBins; ++b) {
        if (count[m][0][b] == 0 || count[m][1][b] == 0) continue;
        width = std::max(width, std::abs(sum[m][0][b] / static_cast<double>(count[m][0][b]) -
                                         sum[m][1][b] / static_cast<double>(count[m][1][b])));
      }
      of_command = 100.0 * width / setup.amplitude;
      const double stroke = highest_output[m] - lowest_output[m];
      if (stroke > 0.0) of_stroke = 100.0 * width / stroke;
      rms = std::sqrt(squared_error[m] / static_cast<double>(error_samples));
    }
    const std::string hysteresis = std::string("hysteresis_") + kModes[m] + "_percent";
    run.summary.push_back({hysteresis, of_command});  // the original key, kept: same value as _of_command
    run.summary.push_back({hysteresis + "_of_command", of_command});
    run.summary.push_back({hysteresis + "_of_stroke", of_stroke});
    run.summary.push_back({std::string("tracking_rms_error_") + kModes[m] + "_m", rms});
  }
  for (const auto& value : run.summary) {
    summary[value.name] = value.value ? nlohmann::json(*value.value) : nlohmann::json(nullptr);
  }
  summary["simulated_time_s"] = simulated;
  summary["samples"] = tick;
  return run;
}

void DescribePiezoTrackingValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  NoteIfAuto(scenario, notes, "run.duration",
             common::FormatQuantity(assembly::BuildPiezoTrackingSetup(scenario).duration_s, "s"));
}

}  // namespace nanoteleop::runner
