#include "assembly/piezo_tracking_setup.h"

#include <cmath>
#include <string>
#include <string_view>

#include "assembly/scenario_errors.h"
#include "common/quantity.h"
#include "common/validation.h"

namespace nanoteleop::assembly {
namespace {

constexpr std::string_view kPiezoCoefficientKey = "piezo.z.piezo_coefficient";
constexpr std::string_view kBoucWenAKey = "piezo.z.bouc_wen_a";
constexpr std::string_view kBoucWenBKey = "piezo.z.bouc_wen_b";
constexpr std::string_view kBoucWenGammaKey = "piezo.z.bouc_wen_gamma";
constexpr std::string_view kCreepFactorKey = "piezo.z.creep_factor";
constexpr std::string_view kCreepReferenceTimeKey = "piezo.z.creep_reference_time";

PiezoTrackingSetup ReadSetup(const config::Scenario& scenario) {
  PiezoTrackingSetup setup;
  setup.offset = scenario.GetQuantity("piezo_tracking.offset");
  setup.amplitude = scenario.GetQuantity("piezo_tracking.amplitude");
  setup.frequency = scenario.GetQuantity("piezo_tracking.frequency");
  setup.time_step = scenario.GetQuantity("piezo_tracking.time_step");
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
  if (setup.time_step * 2 * kPiezoTrackingCommandBins > period) {
    scenario.Fail("piezo_tracking.time_step",
                  "must be at most 1/(200·frequency) (" +
                      common::FormatQuantity(period / (2 * kPiezoTrackingCommandBins), "s") +
                      ") so that each branch covers the 100 command bins");
  }
  const auto duration = scenario.GetQuantityOrAuto("run.duration");
  setup.duration_s = duration ? *duration : static_cast<double>(scenario.GetInteger("piezo_tracking.cycles")) * period;
  if (setup.duration_s < period * (1 - 1e-9)) {
    scenario.Fail("run.duration", "must be at least one period of piezo_tracking.frequency (" +
                                      common::FormatQuantity(period, "s") + ")");
  }
  setup.ticks = std::lround(setup.duration_s / setup.time_step);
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

// The piezo.z.* key a stage validation message is about, by the "<struct>.<field> (" it starts with.
constexpr FieldKey kStageFieldKeys[] = {
    {"bouc_wen.piezo_gain", kPiezoCoefficientKey},
    {"bouc_wen.a", kBoucWenAKey},
    {"bouc_wen.b", kBoucWenBKey, kBoucWenGammaKey},  // B >= |Γ| ties two keys: name Γ when only Γ was given
    {"bouc_wen.gamma", kBoucWenGammaKey},
    {"log_creep.creep_factor", kCreepFactorKey},
    {"log_creep.reference_time", kCreepReferenceTimeKey},
    {"kelvin_voigt_fit.fit_end", kCreepReferenceTimeKey},  // t0 beyond the stage's creep-chain fit window
};

// The open, inverse-compensated and closed-loop stages of the scenario's z axis.
std::vector<actuators::PiezoStage> BuildStages(const config::Scenario& scenario, const PiezoTrackingSetup& setup) {
  const actuators::PiezoAxisParams& z = setup.z_axis;
  const double peak_voltage = (setup.offset + setup.amplitude) / z.hysteresis.piezo_gain;
  if (z.hysteresis.piezo_gain > 0.0 && peak_voltage > z.voltage_max) {
    // The open loop would clip at the amplifier limit and the loop would not be the model's.
    scenario.Fail(scenario.IsDefault(kPiezoCoefficientKey) ? "piezo_tracking.amplitude" : kPiezoCoefficientKey,
                  "the open-loop voltage (offset + amplitude)/d_p (" + common::FormatQuantity(peak_voltage, "V") +
                      ") must stay within the stage's voltage limit (" +
                      common::FormatQuantity(z.voltage_max, "V") + ")");
  }
  return AsScenarioError(
      scenario,
      [&] {
        std::vector<actuators::PiezoStage> stages;
        for (int mode = 0; mode < 3; ++mode) stages.emplace_back(StageParams(z, mode), setup.time_step);
        return stages;
      },
      kStageFieldKeys);
}

}  // namespace

actuators::PiezoAxisParams BuildPiezoZAxisParams(const config::Scenario& scenario) {
  actuators::PiezoAxisParams z = actuators::MakeDefaultZAxisParams();
  z.hysteresis.piezo_gain = scenario.GetQuantity(kPiezoCoefficientKey);
  z.hysteresis.a = scenario.GetQuantity(kBoucWenAKey);
  z.hysteresis.b = scenario.GetQuantity(kBoucWenBKey);
  z.hysteresis.gamma = scenario.GetQuantity(kBoucWenGammaKey);
  z.creep.creep_factor = scenario.GetQuantity(kCreepFactorKey);
  z.creep.reference_time = scenario.GetQuantity(kCreepReferenceTimeKey);
  return z;
}

PiezoTrackingSetup BuildPiezoTrackingSetup(const config::Scenario& scenario) {
  PiezoTrackingSetup setup = ReadSetup(scenario);
  setup.z_axis = BuildPiezoZAxisParams(scenario);
  setup.stages = BuildStages(scenario, setup);
  return setup;
}

}  // namespace nanoteleop::assembly
