// The experiment/run/logging keys, their refusal rules (one test each, message checked), the --vary parser, and a
// seeded fuzz of a valid scenario text: every mutation loads or is refused with a ScenarioError, nothing else.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "config/scenario_schema.h"
#include "runner/experiment_kinds.h"
#include "runner/runner.h"
#include "runner/sweep.h"

namespace nanoteleop::runner {
namespace {

using ::testing::HasSubstr;

std::string RefusalOf(const std::string& yaml) {
  config::Scenario scenario(config::ScenarioSchema());
  try {
    scenario.LoadYamlText(yaml, "s.yaml");
    ValidateExperiment(scenario);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "";
}

std::string VaryRefusal(const std::string& spec) {
  try {
    ParseVary(config::ScenarioSchema(), spec);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "";
}

TEST(RunnerKeys, DefaultsAreDocumentedValues) {
  config::Scenario scenario(config::ScenarioSchema());
  EXPECT_EQ(scenario.GetChoice("experiment.kind"), "force_curve");
  EXPECT_EQ(scenario.GetText("experiment.name"), "unnamed");
  EXPECT_EQ(scenario.GetInteger("run.seed"), 1);
  EXPECT_FALSE(scenario.GetQuantityOrAuto("run.duration").has_value());
  EXPECT_EQ(scenario.GetInteger("logging.every"), 1);
  EXPECT_EQ(scenario.GetInteger("logging.block_rows"), 1024);
  EXPECT_NO_THROW(ValidateExperiment(scenario));
}

TEST(RunnerKeys, RefusesUnknownExperimentKind) {
  EXPECT_EQ(RefusalOf("experiment:\n  kind: teleop\n"),
            "s.yaml:2: experiment.kind: teleop: must be one of force_curve, piezo_tracking, teleoperation, "
            "particle_pushing, stability_map, delay_robustness");
}

TEST(RunnerKeys, RefusesNegativeSeed) {
  EXPECT_EQ(RefusalOf("run:\n  seed: -3\n"), "s.yaml:2: run.seed: -3: must be >= 0");
}

TEST(RunnerKeys, RefusesNonIntegerSeed) {
  EXPECT_EQ(RefusalOf("run:\n  seed: 1.5\n"), "s.yaml:2: run.seed: 1.5: must be an integer");
}

TEST(RunnerKeys, RefusesSeedsThatAreNotWhollyAnInteger) {
  EXPECT_EQ(RefusalOf("run:\n  seed: 3x\n"), "s.yaml:2: run.seed: 3x: must be an integer");
  EXPECT_EQ(RefusalOf("run:\n  seed: 99999999999999999999\n"),
            "s.yaml:2: run.seed: 99999999999999999999: must be an integer");  // beyond long
  EXPECT_EQ(RefusalOf("run:\n  seed: +7\n"), "");
}

TEST(RunnerKeys, RefusesDurationWithoutTimeUnit) {
  EXPECT_THAT(RefusalOf("run:\n  duration: 2 m\n"), HasSubstr("s.yaml:2: run.duration: 2 m: is a length (m); expected a time (s)"));
}

TEST(RunnerKeys, RefusesExplicitDurationForForceCurve) {
  EXPECT_EQ(RefusalOf("run:\n  duration: 2 s\n"),
            "s.yaml:2: run.duration: 2 s: must be auto for experiment.kind = force_curve (the ramps set the duration)");
}

TEST(RunnerKeys, RefusesZeroLoggingEvery) {
  EXPECT_EQ(RefusalOf("logging:\n  every: 0\n"), "s.yaml:2: logging.every: 0: must be > 0");
}

TEST(RunnerKeys, RefusesNegativeBlockRows) {
  EXPECT_EQ(RefusalOf("logging:\n  block_rows: -5\n"), "s.yaml:2: logging.block_rows: -5: must be > 0");
}

TEST(RunnerKeys, RefusesAPiezoStrokeBeyondTheStageRange) {
  EXPECT_EQ(RefusalOf("experiment:\n  kind: piezo_tracking\npiezo_tracking:\n  offset: 3 um\n"),
            "s.yaml:4: piezo_tracking.offset: 3 um: offset + amplitude (11 µm) must stay within the z stage "
            "range (10 µm)");
}

TEST(RunnerKeys, RefusesAPiezoTimeStepTooCoarseForTheBins) {
  EXPECT_EQ(RefusalOf("experiment:\n  kind: piezo_tracking\npiezo_tracking:\n  time_step: 10 ms\n"),
            "s.yaml:4: piezo_tracking.time_step: 10 ms: must be at most 1/(200·frequency) (5 ms) so that each "
            "branch covers the 100 command bins");
}

TEST(RunnerKeys, RefusesAPiezoDurationShorterThanOnePeriod) {
  EXPECT_EQ(RefusalOf("experiment:\n  kind: piezo_tracking\nrun:\n  duration: 0.5 s\n"),
            "s.yaml:4: run.duration: 0.5 s: must be at least one period of piezo_tracking.frequency (1 s)");
}

TEST(RunnerKeys, ModelValidationErrorsBecomeScenarioErrorsNamingTheFile) {
  // Unknown materials are found when the models are built, not by the loader.
  EXPECT_THAT(RefusalOf("tip:\n  material: unobtainium\n"), HasSubstr("s.yaml"));
}

TEST(RunnerVary, ParsesLinearValuesWithUnits) {
  const SweepAxis axis = ParseVary(config::ScenarioSchema(), "tip.radius=10 nm:50 nm:5");
  EXPECT_EQ(axis.column, "tip.radius_m");
  ASSERT_EQ(axis.values.size(), 5u);
  EXPECT_DOUBLE_EQ(axis.values[0], 10e-9);
  EXPECT_DOUBLE_EQ(axis.values[2], 30e-9);
  EXPECT_DOUBLE_EQ(axis.values[4], 50e-9);
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("tip.radius=" + axis.texts[1]);  // the text form round-trips through the loader
  EXPECT_DOUBLE_EQ(scenario.GetQuantity("tip.radius"), 20e-9);
}

TEST(RunnerVary, ParsesPercentAndLogSpacing) {
  const SweepAxis rh = ParseVary(config::ScenarioSchema(), "environment.relative_humidity=10%:90%:9");
  EXPECT_EQ(rh.column, "environment.relative_humidity_1");
  ASSERT_EQ(rh.values.size(), 9u);
  EXPECT_NEAR(rh.values[4], 0.5, 1e-15);
  const SweepAxis speed = ParseVary(config::ScenarioSchema(), "force_curve.speed=0.1 um/s:10 um/s:3:log");
  ASSERT_EQ(speed.values.size(), 3u);
  EXPECT_NEAR(speed.values[1], 1e-6, 1e-20);
  EXPECT_EQ(speed.column, "force_curve.speed_m_per_s");
}

// Column names follow docs/conventions.md's unit suffixes: a product joins its factors with '_', a power is its
// digit.
TEST(RunnerVary, ColumnsSpellProductsAndPowers) {
  EXPECT_EQ(ParseVary(config::ScenarioSchema(), "master.damping=0.1 N*s/m:1 N*s/m:2").column,
            "master.damping_N_s_per_m");
  EXPECT_EQ(
      ParseVary(config::ScenarioSchema(), "interaction.capillary.molar_volume=1e-5 m^3/mol:2e-5 m^3/mol:2").column,
      "interaction.capillary.molar_volume_m3_per_mol");
}

TEST(RunnerVary, RefusesMissingEquals) {
  EXPECT_EQ(VaryRefusal("tip.radius"),
            "--vary: tip.radius: must be key=start:stop:count[:log], e.g. tip.radius=\"10 nm:50 nm:5\"");
}

TEST(RunnerVary, RefusesUnknownKeyWithSuggestion) {
  EXPECT_EQ(VaryRefusal("tip.radus=1 nm:2 nm:2"), "--vary: tip.radus=1 nm:2 nm:2: unknown key (did you mean tip.radius?)");
}

TEST(RunnerVary, RefusesNonNumericKey) {
  EXPECT_EQ(VaryRefusal("tip.material=a:b:2"), "--vary: tip.material=a:b:2: only quantity and integer keys can be varied");
}

TEST(RunnerVary, RefusesWrongShape) {
  EXPECT_EQ(VaryRefusal("tip.radius=1 nm:2 nm"),
            "--vary: tip.radius=1 nm:2 nm: must be key=start:stop:count or key=start:stop:count:log");
}

TEST(RunnerVary, RefusesBadCount) {
  EXPECT_EQ(VaryRefusal("tip.radius=1 nm:2 nm:0"),
            "--vary: tip.radius=1 nm:2 nm:0: count \"0\" must be an integer in [1, 100000]");
}

TEST(RunnerVary, RefusesNonNumericCountAndIntegerValues) {
  EXPECT_EQ(VaryRefusal("tip.radius=1 nm:2 nm:3.5"),
            "--vary: tip.radius=1 nm:2 nm:3.5: count \"3.5\" must be an integer in [1, 100000]");
  EXPECT_EQ(VaryRefusal("run.seed=1:2x:2"), "--vary: run.seed=1:2x:2: \"2x\" must be an integer");
}

TEST(RunnerVary, RefusesWrongDimension) {
  EXPECT_THAT(VaryRefusal("tip.radius=1 V:2 nm:3"), HasSubstr("\"1 V\" is a voltage (V); expected a length (m)"));
}

TEST(RunnerVary, RefusesLogSpacingThroughZero) {
  EXPECT_EQ(VaryRefusal("interaction.electrostatic.bias=0 V:3 V:4:log"),
            "--vary: interaction.electrostatic.bias=0 V:3 V:4:log: log spacing needs start and stop of the same "
            "sign, non-zero");
}

// --- fuzz ---

const char* const kValidScenario =
    "experiment:\n  kind: force_curve\n  name: fuzz\nrun:\n  seed: 7\ntip:\n  radius: 20 nm\n  material: silicon\n"
    "sample:\n  material: silicon_dioxide\nenvironment:\n  relative_humidity: 40 %\n  temperature: 25 °C\n"
    "interaction:\n  capillary:\n    contact_angle: 20 deg\n  contact:\n    model: dmt\ncantilever:\n"
    "  stiffness: 0.2 N/m\nforce_curve:\n  start: 200 nm\n  end: -10 nm\n  speed: 1 um/s\nlogging:\n  every: 2\n";

std::string Mutate(std::string text, std::mt19937_64& rng) {
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  std::vector<std::string> lines;
  {
    std::stringstream stream(text);
    for (std::string line; std::getline(stream, line);) lines.push_back(line);
  }
  static const char* const kUnits[] = {"nm", "m", "N/m", "V", "%", "deg", "kHz", "J", "", "um/s", "K", "nN", "xyz"};
  static const char* const kKeys[] = {"tip", "radius", "run", "seed", "foo", "logging", "every", "kind", "..", "a.b"};
  switch (pick(7)) {
    case 0:  // delete a character
      if (!text.empty()) text.erase(pick(text.size()), 1);
      return text;
    case 1: {  // duplicate a line
      const std::size_t i = pick(lines.size());
      lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
      break;
    }
    case 2: {  // change a unit
      const std::size_t i = pick(lines.size());
      const auto space = lines[i].rfind(' ');
      if (space != std::string::npos && space + 1 < lines[i].size()) lines[i] = lines[i].substr(0, space + 1) + kUnits[pick(std::size(kUnits))];
      break;
    }
    case 3: {  // random key
      const std::size_t i = pick(lines.size());
      const auto colon = lines[i].find(':');
      const auto indent = lines[i].find_first_not_of(' ');
      if (colon != std::string::npos && indent != std::string::npos) {
        lines[i] = lines[i].substr(0, indent) + kKeys[pick(std::size(kKeys))] + lines[i].substr(colon);
      }
      break;
    }
    case 4:  // insert a random byte
      text.insert(pick(text.size() + 1), 1, static_cast<char>(pick(256)));
      return text;
    case 5: {  // swap two lines
      std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
      break;
    }
    default: {  // replace a value by a random number
      const std::size_t i = pick(lines.size());
      const auto colon = lines[i].find(": ");
      if (colon != std::string::npos) {
        lines[i] = lines[i].substr(0, colon + 2) + std::to_string(std::uniform_real_distribution<double>(-1e3, 1e3)(rng));
      }
      break;
    }
  }
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

TEST(RunnerKeysFuzz, MutationsLoadOrAreRefusedWithOneLine) {
  std::mt19937_64 rng(20261214);
  int loaded = 0;
  int refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text = kValidScenario;
    const int mutations = 1 + static_cast<int>(rng() % 3);
    for (int m = 0; m < mutations; ++m) text = Mutate(text, rng);
    config::Scenario scenario(config::ScenarioSchema());
    try {
      scenario.LoadYamlText(text, "fuzz.yaml");
      ValidateExperiment(scenario);
      ++loaded;
    } catch (const config::ScenarioError& error) {
      const std::string message = error.what();
      EXPECT_FALSE(message.empty());
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      ++refused;
    } catch (const std::exception& error) {
      ADD_FAILURE() << "trial " << trial << " threw a non-ScenarioError: " << error.what() << "\n" << text;
    }
  }
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(loaded, 100);
  EXPECT_GT(refused, 100);
}

}  // namespace
}  // namespace nanoteleop::runner

namespace nanoteleop::runner {
namespace {

// --- keys a run does not use (runner.h ValidateExperiment) ----------------------------------------------------------

std::vector<std::string> WarningsOf(const std::string& yaml) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlText(yaml, "s.yaml");
  return ValidateExperiment(scenario);
}

TEST(RunnerUnusedKeys, AKeyOfAnotherKindIsRefusedNamingBothKinds) {
  EXPECT_EQ(RefusalOf("pushing:\n  speed: 3 nm/s\n"),
            "s.yaml:2: pushing.speed: 3 nm/s: is not used by experiment.kind = force_curve: it is a key of "
            "particle_pushing (remove it, or set experiment.kind = particle_pushing)");
  EXPECT_EQ(RefusalOf("experiment:\n  kind: piezo_tracking\nforce_curve:\n  speed: 2 um/s\n"),
            "s.yaml:4: force_curve.speed: 2 um/s: is not used by experiment.kind = piezo_tracking: it is a key of "
            "force_curve (remove it, or set experiment.kind = force_curve)");
}

TEST(RunnerUnusedKeys, SharedKeysGiveOneWarningLine) {
  // piezo_tracking has no tip–sample interaction: the tip and the controller are given for other kinds.
  const std::vector<std::string> warnings =
      WarningsOf("experiment:\n  kind: piezo_tracking\ntip:\n  radius: 31 nm\ncontroller:\n  virtual_damping: 1 N*s/m\n");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "not used by experiment.kind = piezo_tracking with these settings (given for other kinds, commands or "
            "options that are off): tip.radius, controller.virtual_damping");
  // logging.every is read by the force curve's run itself (ExperimentKind::run_keys), not by its builders.
  EXPECT_TRUE(WarningsOf("logging:\n  every: 3\ntip:\n  radius: 31 nm\n").empty());
  // A value equal to the default's text does not count as given (scenario.resolved.yaml writes every key).
  EXPECT_TRUE(WarningsOf("pushing:\n  speed: " + config::Scenario(config::ScenarioSchema()).GetRawText("pushing.speed") +
                         "\n")
                  .empty());
}

TEST(RunnerUnusedKeys, StabilityMapDoesNotUseLoggingEvery) {
  const std::vector<std::string> warnings = WarningsOf("experiment:\n  kind: stability_map\nlogging:\n  every: 5\n");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr(": logging.every"));
}

// The grid kinds build each cell from a copy of the scenario; the keys the cells read are used by the run, so they
// are not listed (master.max_force, master.damping reach every cell's device), while a key every cell overrides
// (the map's own controller.architecture per cell) still counts as unused.
TEST(RunnerUnusedKeys, GridKindsCountTheKeysTheirCellsRead) {
  const std::string device = "master:\n  max_force: 2.5 N\n  damping: 0.6 N*s/m\n";
  EXPECT_TRUE(WarningsOf("experiment:\n  kind: stability_map\n" + device +
                         "stability_map:\n  position_scale_count: 1\n  force_scale_count: 1\n")
                  .empty());
  EXPECT_TRUE(WarningsOf("experiment:\n  kind: delay_robustness\n" + device +
                         "delay_robustness:\n  delays: 0 ms\n  loss_probabilities: 0\n")
                  .empty());
  const std::vector<std::string> warnings =
      WarningsOf("experiment:\n  kind: stability_map\n" + device +
                 "controller:\n  architecture: four_channel\nstability_map:\n  controllers: force_reflecting\n"
                 "  position_scale_count: 1\n  force_scale_count: 1\n");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("options that are off): controller.architecture"));
}

// What makes the check sound: every key a kind's run reads is read by its validation or listed in run_keys, so a
// key the check lets through is one the run uses. Each kind runs in memory (no out_dir) on its defaults, shortened
// where the default is long.
TEST(RunnerUnusedKeys, EveryKeyARunReadsIsCountedByTheCheck) {
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"force_curve", ""},
      {"piezo_tracking", "piezo_tracking:\n  cycles: 1\n"},
      {"teleoperation", "run:\n  duration: 1 s\n"},
      {"particle_pushing", "run:\n  duration: 1 s\n"},
      {"stability_map", "stability_map:\n  position_scale_count: 2\n  force_scale_count: 2\n"},
      {"delay_robustness", "delay_robustness:\n  delays: 0 ms, 50 ms\n  loss_probabilities: 0, 0.1\n"},
  };
  for (const auto& [name, extra] : kinds) {
    config::Scenario scenario(config::ScenarioSchema());
    scenario.LoadYamlText("experiment:\n  kind: " + name + "\n" + extra, "s.yaml");
    ValidateExperiment(scenario);
    const std::vector<std::string> validated = scenario.ReadKeys();
    scenario.ForgetReads();
    nlohmann::json summary;
    const ExperimentKind& kind = FindExperimentKind(scenario);
    RunOptions options;  // no out_dir: in memory
    kind.run(scenario, options, summary);
    for (const std::string& key : scenario.ReadKeys()) {
      const bool counted = std::find(validated.begin(), validated.end(), key) != validated.end() ||
                           std::find(kind.run_keys.begin(), kind.run_keys.end(), key) != kind.run_keys.end();
      EXPECT_TRUE(counted) << name << " reads " << key << " only while running";
    }
  }
}

}  // namespace
}  // namespace nanoteleop::runner
