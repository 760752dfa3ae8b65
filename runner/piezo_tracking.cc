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
#include "common/quantity.h"
#include "common/validation.h"
#include "runner/log_writer.h"
#include "runner/scenario_errors.h"

namespace nanoteleop::runner {
namespace {

constexpr int kBins = 100;
constexpr const char* kPiezoCoefficientKey = "piezo.z.piezo_coefficient";
constexpr const char* kBoucWenAKey = "piezo.z.bouc_wen_a";
constexpr const char* kBoucWenBKey = "piezo.z.bouc_wen_b";
constexpr const char* kBoucWenGammaKey = "piezo.z.bouc_wen_gamma";
constexpr const char* kCreepFactorKey = "piezo.z.creep_factor";
constexpr const char* kCreepReferenceTimeKey = "piezo.z.creep_reference_time";
constexpr const char* kModes[] = {"open_loop", "inverse_compensated", "closed_loop"};

struct TrackingSetup {
  double offset, amplitude, frequency, dt, duration;
  long ticks;
};

TrackingSetup ReadSetup(const config::Scenario& scenario) {
  TrackingSetup setup{};
  setup.offset = scenario.GetQuantity("piezo_tracking.offset");
  setup.amplitude = scenario.GetQuantity("piezo_tracking.amplitude");
  setup.frequency = scenario.GetQuantity("piezo_tracking.frequency");
  setup.dt = scenario.GetQuantity("piezo_tracking.time_step");
  const double range = actuators::MakeDefaultZAxisParams().range_max;
  if (setup.offset + setup.amplitude > range) {
    // Name the key the user gave (the amplitude when both or neither were given).
    const bool offset_given = !scenario.IsDefault("piezo_tracking.offset");
    const bool amplitude_given = !scenario.IsDefault("piezo_tracking.amplitude");
    scenario.Fail(offset_given && !amplitude_given ? "piezo_tracking.offset" : "piezo_tracking.amplitude",
                  "offset + amplitude (" + common::FormatQuantity(setup.offset + setup.amplitude, "m") +
                      ") must stay within the z stage range (" + common::FormatQuantity(range, "m") + ")");
  }
  const double period = 1.0 / setup.frequency;
  if (setup.dt * 2 * kBins > period) {
    scenario.Fail("piezo_tracking.time_step", "must be at most 1/(200·frequency) (" +
                                                  common::FormatQuantity(period / (2 * kBins), "s") +
                                                  ") so that each branch covers the 100 command bins");
  }
  const auto duration = scenario.GetQuantityOrAuto("run.duration");
  setup.duration = duration ? *duration : static_cast<double>(scenario.GetInteger("piezo_tracking.cycles")) * period;
  if (setup.duration < period * (1 - 1e-9)) {
    scenario.Fail("run.duration", "must be at least one period of piezo_tracking.frequency (" +
                                      common::FormatQuantity(period, "s") + ")");
  }
  setup.ticks = std::lround(setup.duration / setup.dt);
  if (setup.ticks > 100'000'000) scenario.Fail("run.duration", "gives more than 1e8 ticks; raise piezo_tracking.time_step");
  return setup;
}

actuators::PiezoStageParams StageParams(const actuators::PiezoAxisParams& z_axis, int mode) {
  actuators::PiezoStageParams params;
  auto& z = params.axes[2];
  z = z_axis;
  z.mode = mode == 2 ? actuators::PiezoAxisMode::kClosedLoop : actuators::PiezoAxisMode::kOpenLoop;
  z.inverse_feedforward = mode == 1;
  return params;
}

// Which scenario key a stage validation message is about, by the "<struct>.<field> (" it starts with.
struct MessageKey {
  const char* field;
  const char* key;
};
constexpr MessageKey kMessageKeys[] = {
    {"bouc_wen.piezo_gain", kPiezoCoefficientKey},
    {"bouc_wen.a", kBoucWenAKey},
    {"bouc_wen.b", kBoucWenBKey},
    {"bouc_wen.gamma", kBoucWenGammaKey},
    {"log_creep.creep_factor", kCreepFactorKey},
    {"log_creep.reference_time", kCreepReferenceTimeKey},
    {"kelvin_voigt_fit.fit_end", kCreepReferenceTimeKey},  // t0 beyond the stage's creep-chain fit window
};

// A stage validation message names a struct field ("bouc_wen.b (…) must be …"): fail on the piezo.z.* key it is
// about (source, key, value as written, then the stage's own message). Returns when no key matches.
void FailOnTheKeyOf(const config::Scenario& scenario, std::string_view message) {
  for (const MessageKey& entry : kMessageKeys) {
    const std::string prefix = std::string(entry.field) + " (";
    if (message.substr(0, prefix.size()) != prefix) continue;
    // B >= |Γ| ties two keys: name Γ when only Γ was given.
    const bool gamma_instead = std::string_view(entry.key) == kBoucWenBKey && scenario.IsDefault(kBoucWenBKey) &&
                               !scenario.IsDefault(kBoucWenGammaKey);
    scenario.Fail(gamma_instead ? kBoucWenGammaKey : entry.key, message);
  }
}

// The open, inverse-compensated and closed-loop stages of the scenario's z axis.
std::vector<actuators::PiezoStage> BuildStages(const config::Scenario& scenario, const TrackingSetup& setup) {
  const actuators::PiezoAxisParams z = ReadZAxisParams(scenario);
  const double peak_voltage = (setup.offset + setup.amplitude) / z.hysteresis.piezo_gain;
  if (z.hysteresis.piezo_gain > 0.0 && peak_voltage > z.voltage_max) {
    // The open loop would clip at the amplifier limit and the loop would not be the model's.
    scenario.Fail(scenario.IsDefault(kPiezoCoefficientKey) ? "piezo_tracking.amplitude" : kPiezoCoefficientKey,
                  "the open-loop voltage (offset + amplitude)/d_p (" + common::FormatQuantity(peak_voltage, "V") +
                      ") must stay within the stage's voltage limit (" +
                      common::FormatQuantity(z.voltage_max, "V") + ")");
  }
  return AsScenarioError(scenario, [&] {
    try {
      std::vector<actuators::PiezoStage> stages;
      for (int mode = 0; mode < 3; ++mode) stages.emplace_back(StageParams(z, mode), setup.dt);
      return stages;
    } catch (const common::ValidationError& error) {
      FailOnTheKeyOf(scenario, error.what());
      throw;
    }
  });
}

}  // namespace

actuators::PiezoAxisParams ReadZAxisParams(const config::Scenario& scenario) {
  actuators::PiezoAxisParams z = actuators::MakeDefaultZAxisParams();
  z.hysteresis.piezo_gain = scenario.GetQuantity(kPiezoCoefficientKey);
  z.hysteresis.a = scenario.GetQuantity(kBoucWenAKey);
  z.hysteresis.b = scenario.GetQuantity(kBoucWenBKey);
  z.hysteresis.gamma = scenario.GetQuantity(kBoucWenGammaKey);
  z.creep.creep_factor = scenario.GetQuantity(kCreepFactorKey);
  z.creep.reference_time = scenario.GetQuantity(kCreepReferenceTimeKey);
  return z;
}

void ValidatePiezoTracking(const config::Scenario& scenario) {
  const TrackingSetup setup = ReadSetup(scenario);
  (void)BuildStages(scenario, setup);
}

RunResult RunPiezoTrackingExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary) {
  const TrackingSetup setup = ReadSetup(scenario);
  const std::vector<actuators::PiezoStage> stages = BuildStages(scenario, setup);
  std::array<actuators::PiezoStageState, 3> states{};
  const long every = scenario.GetInteger("logging.every");
  LogWriter log((std::filesystem::path(options.out_dir) / "log.csv").string(),
                "sequence,time_s,command_m,open_loop_m,inverse_compensated_m,closed_loop_m,open_loop_voltage_V",
                scenario.GetInteger("logging.block_rows"));

  const double period = 1.0 / setup.frequency;
  const long period_ticks = std::lround(period / setup.dt);
  const long last_period_start = (setup.ticks / period_ticks - 1) * period_ticks;  // last complete period
  // Per mode, per branch (0 ascending, 1 descending), per bin: sum and count of x.
  std::array<std::array<std::array<double, kBins>, 2>, 3> sum{};
  std::array<std::array<std::array<long, kBins>, 2>, 3> count{};
  std::array<double, 3> squared_error{};
  std::array<double, 3> lowest_output{}, highest_output{};
  lowest_output.fill(std::numeric_limits<double>::infinity());
  highest_output.fill(-std::numeric_limits<double>::infinity());
  long error_samples = 0;

  RunResult run;
  const auto wall_start = std::chrono::steady_clock::now();
  long tick = 0;
  char line[256];
  for (; tick < setup.ticks; ++tick) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      run.interrupted = true;
      break;
    }
    const double t = static_cast<double>(tick + 1) * setup.dt;  // outputs are at the end of the tick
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
      const int n = std::snprintf(line, sizeof line, "%ld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", tick, t,
                                  command.position.z(), x[0], x[1], x[2], open_loop_voltage);
      log.Append(std::string_view(line, static_cast<std::size_t>(std::max(n, 0))));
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
  const double simulated = static_cast<double>(tick) * setup.dt;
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
             common::FormatQuantity(static_cast<double>(scenario.GetInteger("piezo_tracking.cycles")) /
                                        scenario.GetQuantity("piezo_tracking.frequency"),
                                    "s"));
}

}  // namespace nanoteleop::runner
