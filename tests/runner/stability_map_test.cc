// experiment.kind = stability_map (runner/stability_map.h): a small map on the shipped experiment's scenario, checked
// against the coupled-stability bound computed here from its closed form, plus determinism and the refusals.
#include "runner/stability_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario_schema.h"
#include "runner/runner.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

config::Scenario ShippedMap() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/stability_map.yaml");
  return scenario;
}

using Row = std::map<std::string, std::string>;

std::vector<Row> ReadLog(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> header;
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (header.empty()) {
      header = fields;
      continue;
    }
    EXPECT_EQ(fields.size(), header.size()) << line;
    Row row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The shipped map cut to `controller` at α_p = 1e-5 and α_f = 1e7 … 10^9.5 in half decades (6 cells).
config::Scenario HalfDecadesAtTheLargestPositionScale(const std::string& controller) {
  config::Scenario scenario = ShippedMap();
  scenario.ApplySet("stability_map.controllers=" + controller);
  scenario.ApplySet("stability_map.position_scale_min=1e-5");
  scenario.ApplySet("stability_map.position_scale_max=1e-5");
  scenario.ApplySet("stability_map.position_scale_count=1");
  scenario.ApplySet("stability_map.force_scale_min=1e7");
  scenario.ApplySet("stability_map.force_scale_max=3.1622776601683795e9");
  scenario.ApplySet("stability_map.force_scale_count=6");
  return scenario;
}

class StabilityMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("stability_map_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  RunResult Run(const config::Scenario& scenario, const std::string& name, const std::atomic<bool>* stop = nullptr) {
    RunOptions options;
    options.out_dir = (root_ / name).string();
    options.stop = stop;
    return RunExperiment(scenario, options);
  }
  fs::path root_;
};

// Force-reflecting servo at α_p = 1e-5 and α_f = 1e7 … 10^9.5 in half decades: felt stiffness 20 N/m … 6.3 kN/m
// against the coupled bound ≈ 1.55 kN/m of the shipped scenario.
TEST_F(StabilityMapTest, ForceReflectingPassiveBelowAndNotPassiveBeyondTheCoupledBound) {
  config::Scenario scenario = HalfDecadesAtTheLargestPositionScale("force_reflecting");
  const RunResult result = Run(scenario, "fr");
  ASSERT_TRUE(result.ok) << result.message;
  ASSERT_EQ(result.rows, 6);

  // Coupled stability of scheme (a), docs/models.md §9.4 (V18): K < b/τ + b²/m + k_h·b·τ/m, with the hand and device
  // lumped (m = m_h + m_m, b = b_h + b_m + b_v) and τ = force-filter lag + one tick.
  const double m = scenario.GetQuantity("operator.mass") + scenario.GetQuantity("master.mass");
  const double b = scenario.GetQuantity("operator.damping") + scenario.GetQuantity("master.damping") +
                   scenario.GetQuantity("controller.virtual_damping");
  const double k_h = scenario.GetQuantity("operator.stiffness");
  const double tau = 1.0 / (2 * kPi * scenario.GetQuantity("controller.force_filter_cutoff")) +
                     1.0 / scenario.GetQuantity("loop.rate");
  const double bound = b / tau + b * b / m + k_h * b * tau / m;
  EXPECT_NEAR(bound, 1547.25, 0.01);  // the printed value of experiments/stability_map.md (its 6 digits)

  const std::vector<Row> rows = ReadLog(root_ / "fr" / "log.csv");
  ASSERT_EQ(rows.size(), 6u);
  int below = 0, beyond = 0;
  for (const Row& row : rows) {
    // Same closed form evaluated in the runner: only rounding differs (a few ulps × the 4 terms; 1e-9 is ample).
    EXPECT_NEAR(std::stod(row.at("coupled_max_felt_stiffness_N_per_m")), bound, 1e-9 * bound);
    // Felt stiffness = α_f·α_p·k_e with k_e = k_c·k_n/(k_c + k_n) just under k_c = 0.2 N/m (k_n ~ 100 N/m ≫ k_c).
    const double impedance_scale = std::stod(row.at("force_scale")) * std::stod(row.at("position_scale"));
    const double felt = std::stod(row.at("felt_stiffness_N_per_m"));
    EXPECT_GT(felt, 0.99 * 0.2 * impedance_scale);
    EXPECT_LT(felt, 0.2 * impedance_scale);
    EXPECT_EQ(row.at("contact"), "1") << "every cell must touch the surface";
    // Away from the bound by a factor 2 either side: the transition measured on the shipped map lies at 1–2.3× the
    // bound (friction, clipping and the jump-in transient are not in the linear model), so these cells must agree.
    if (felt < 0.5 * bound) {
      ++below;
      EXPECT_EQ(row.at("passive"), "1") << "K = " << felt;
      EXPECT_EQ(row.at("stable"), "1") << "K = " << felt;
      EXPECT_EQ(row.at("predicted_stable"), "1");
    } else if (felt > 2.0 * bound) {
      ++beyond;
      EXPECT_EQ(row.at("passive"), "0") << "K = " << felt;
      EXPECT_EQ(row.at("stable"), "0") << "K = " << felt;
      EXPECT_EQ(row.at("reason"), "not_passive");
      EXPECT_EQ(row.at("predicted_stable"), "0");
      EXPECT_LT(std::stod(row.at("min_energy_observed_J")), -1e-6);
    }
  }
  EXPECT_EQ(below, 4);  // K = 20, 63, 200, 632 N/m
  EXPECT_EQ(beyond, 1);  // K = 6.3 kN/m

  std::ifstream in(root_ / "fr" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary.at("cells"), 6);
  EXPECT_EQ(summary.at("passive_cells"), 4);
  const nlohmann::json& fr = summary.at("controllers").at("force_reflecting");
  EXPECT_NEAR(fr.at("predicted_max_felt_stiffness_N_per_m").get<double>(), bound, 1e-9 * bound);
  EXPECT_NEAR(fr.at("colgate_schenkel_max_stiffness_N_per_m").get<double>(), 600.0, 1e-9);  // 2(0.5 − 0.2)/1 ms
  EXPECT_LE(fr.at("max_stable_impedance_scale").get<double>(), 1e4 * (1 + 1e-12));
  EXPECT_GE(fr.at("min_unstable_impedance_scale").get<double>(), 1e4 * (1 - 1e-12));
}

// Four-channel with the slave's disturbance observer (controller.acceleration_estimate = observer, the default;
// teleop/controller.h (c)) at α_p = 1e-5, α_f = 1e7 … 10^9.5: the slave tracks α_p·p_MH stiffly, the hand feels
// α_f·f_T_S, so the coupled bound is scheme (a)'s with no loop damping, b = b_h + b_m (teleop/controller_two_port.h).
// Cells below half of it are passive, the one beyond twice it is not; with the differentiator every cell loses energy
// from the approach on (the quantised encoder's acceleration spikes through C4), the map's old 0.09.
TEST_F(StabilityMapTest, FourChannelWithTheObserverFollowsItsCoupledBound) {
  config::Scenario scenario = HalfDecadesAtTheLargestPositionScale("four_channel");
  const RunResult result = Run(scenario, "fc");
  ASSERT_TRUE(result.ok) << result.message;
  const double m = scenario.GetQuantity("operator.mass") + scenario.GetQuantity("master.mass");
  const double b = scenario.GetQuantity("operator.damping") + scenario.GetQuantity("master.damping");
  const double k_h = scenario.GetQuantity("operator.stiffness");
  const double tau = 1.0 / (2 * kPi * scenario.GetQuantity("controller.force_filter_cutoff")) +
                     1.0 / scenario.GetQuantity("loop.rate");
  const double bound = b / tau + b * b / m + k_h * b * tau / m;
  EXPECT_NEAR(bound, 1430.14, 0.01);  // experiments/stability_map.md's printed value
  int below = 0, beyond = 0;
  for (const Row& row : ReadLog(root_ / "fc" / "log.csv")) {
    EXPECT_NEAR(std::stod(row.at("coupled_max_felt_stiffness_N_per_m")), bound, 1e-9 * bound);
    const double felt = std::stod(row.at("felt_stiffness_N_per_m"));
    EXPECT_EQ(row.at("contact"), "1");
    if (felt < 0.5 * bound) {
      ++below;
      EXPECT_EQ(row.at("passive"), "1") << "K = " << felt;
      EXPECT_EQ(row.at("predicted_stable"), "1");
    } else if (felt > 2.0 * bound) {
      ++beyond;
      EXPECT_EQ(row.at("passive"), "0") << "K = " << felt;
      EXPECT_EQ(row.at("predicted_stable"), "0");
    }
  }
  EXPECT_EQ(below, 4);   // K = 20, 63, 200, 632 N/m
  EXPECT_EQ(beyond, 1);  // K = 6.3 kN/m
  std::ifstream in(root_ / "fc" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const nlohmann::json& fc = summary.at("controllers").at("four_channel");
  // No rendered damping either: Colgate–Schenkel 2·b_m/T = 2·0.5/1 ms.
  EXPECT_NEAR(fc.at("colgate_schenkel_max_stiffness_N_per_m").get<double>(), 1000.0, 1e-9);

  scenario.ApplySet("controller.acceleration_estimate=differentiator");
  scenario.ApplySet("stability_map.force_scale_count=2");
  ASSERT_TRUE(Run(scenario, "fc_differentiator").ok);
  for (const Row& row : ReadLog(root_ / "fc_differentiator" / "log.csv")) {
    EXPECT_EQ(row.at("passive"), "0");
    EXPECT_LT(std::stod(row.at("first_deficit_time_s")), std::stod(row.at("jump_in_time_s")));
  }
}

// Position–position and virtual coupling drive the slave's force (session/slave_side.h step 2b) through the same
// coupling at both scales, so the felt stiffness is the coupling in series with α_f·α_p·k_e
// (teleop/controller_two_port.h) and stays below the coupled bound: every cell on either side of the impedance scale
// where α_f·α_p·k_e alone would cross it (7.7e3 for force_reflecting) is predicted stable and observed passive.
// With K_c raised to 20 kN/m the bound is reached at a finite scale: the prediction flips there (the cells beyond
// it clip the 3 N device, so their verdict is inconclusive and not compared).
TEST_F(StabilityMapTest, CouplingLawsFeelTheSeriesStiffnessAndArePassiveAcrossTheScaledBound) {
  config::Scenario scenario = ShippedMap();
  scenario.ApplySet("stability_map.controllers=position_position,virtual_coupling");
  scenario.ApplySet("stability_map.position_scale_min=1e-5");
  scenario.ApplySet("stability_map.position_scale_max=1e-5");
  scenario.ApplySet("stability_map.position_scale_count=1");
  scenario.ApplySet("stability_map.force_scale_min=1e7");
  scenario.ApplySet("stability_map.force_scale_max=1e10");
  scenario.ApplySet("stability_map.force_scale_count=4");  // α_f·α_p = 1e2 … 1e5, across 7.7e3 and 2.2e4
  const RunResult result = Run(scenario, "coupling");
  ASSERT_TRUE(result.ok) << result.message;
  const std::vector<Row> rows = ReadLog(root_ / "coupling" / "log.csv");
  ASSERT_EQ(rows.size(), 8u);
  for (const Row& row : rows) {
    const double k_c = scenario.GetQuantity(row.at("controller") == "position_position"
                                                ? "controller.master_pd_stiffness"
                                                : "controller.coupling_stiffness");
    // k_e just under k_c = 0.2 N/m (as in the force-reflecting test), so K' = α_f·α_p·k_e within 1 %.
    const double scaled = 0.2 * std::stod(row.at("impedance_scale"));
    const double felt = std::stod(row.at("felt_stiffness_N_per_m"));
    EXPECT_NEAR(felt, k_c * scaled / (k_c + scaled), 0.01 * felt);
    EXPECT_EQ(row.at("coupled_max_impedance_scale"), "") << "a coupling below the bound never reaches it";
    EXPECT_EQ(row.at("predicted_stable"), "1");
    EXPECT_EQ(row.at("contact"), "1");
    EXPECT_EQ(row.at("passive"), "1") << row.at("controller") << " at α_f = " << row.at("force_scale");
    EXPECT_EQ(row.at("stable"), "1");
  }
  std::ifstream in(root_ / "coupling" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary.at("agreement_with_analysis_by_controller").at("position_position"), 1.0);
  EXPECT_EQ(summary.at("agreement_with_analysis_by_controller").at("virtual_coupling"), 1.0);

  // The stiff coupling: the bound K_max·K_c/(K_c − K_max) in impedance scale, from the closed forms.
  scenario.ApplySet("controller.master_pd_stiffness=2e4 N/m");
  scenario.ApplySet("stability_map.controllers=position_position");
  scenario.ApplySet("stability_map.force_scale_min=1e9");
  scenario.ApplySet("stability_map.force_scale_max=1e10");
  scenario.ApplySet("stability_map.force_scale_count=2");
  scenario.ApplySet("stability_map.duration=1 s");
  ASSERT_TRUE(Run(scenario, "stiff").ok);
  const std::vector<Row> stiff = ReadLog(root_ / "stiff" / "log.csv");
  ASSERT_EQ(stiff.size(), 2u);
  const double bound = std::stod(stiff[0].at("coupled_max_felt_stiffness_N_per_m"));
  const double k_e = std::stod(stiff[0].at("felt_stiffness_N_per_m")) * 2e4 /
                     (2e4 - std::stod(stiff[0].at("felt_stiffness_N_per_m"))) / 1e4;  // K' / (α_f·α_p)
  EXPECT_NEAR(std::stod(stiff[0].at("coupled_max_impedance_scale")), bound * 2e4 / (2e4 - bound) / k_e,
              1e-9 * bound / k_e);
  EXPECT_EQ(stiff[0].at("predicted_stable"), "1");  // α_f·α_p = 1e4 < 2.9e4
  EXPECT_EQ(stiff[1].at("predicted_stable"), "0");  // α_f·α_p = 1e5
}

TEST_F(StabilityMapTest, SameScenarioAndSeedGiveAByteIdenticalLog) {
  config::Scenario scenario = ShippedMap();
  scenario.ApplySet("stability_map.controllers=force_reflecting,virtual_coupling");
  scenario.ApplySet("stability_map.force_scale_count=2");
  scenario.ApplySet("stability_map.position_scale_count=2");
  scenario.ApplySet("stability_map.duration=1.5 s");
  ASSERT_TRUE(Run(scenario, "a").ok);
  ASSERT_TRUE(Run(scenario, "b").ok);
  const std::string a = ReadFile(root_ / "a" / "log.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 9);  // header + 2 × 2 × 2 cells
  EXPECT_EQ(a, ReadFile(root_ / "b" / "log.csv"));
}

TEST_F(StabilityMapTest, StopFlagInterruptsAndKeepsTheHeader) {
  config::Scenario scenario = ShippedMap();
  scenario.ApplySet("stability_map.force_scale_count=2");
  scenario.ApplySet("stability_map.position_scale_count=1");
  const std::atomic<bool> stop{true};
  const RunResult result = Run(scenario, "stopped", &stop);
  EXPECT_TRUE(result.interrupted);
  EXPECT_EQ(result.rows, 0);
  EXPECT_THAT(ReadFile(root_ / "stopped" / "log.csv"), HasSubstr("sequence,controller,force_scale,position_scale,"));
}

struct Refusal {
  std::string set;
  std::string message;
};

class StabilityMapRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(StabilityMapRefusalTest, IsRefusedWithTheKeyAndTheRule) {
  config::Scenario scenario = ShippedMap();
  try {
    scenario.ApplySet(GetParam().set);
    ValidateExperiment(scenario);
    FAIL() << GetParam().set << " was accepted";
  } catch (const config::ScenarioError& error) {
    EXPECT_THAT(error.what(), HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, StabilityMapRefusalTest,
    ::testing::Values(
        Refusal{"stability_map.controllers=force_reflecting,telepathy",
                "--set: stability_map.controllers: force_reflecting,telepathy: names an unknown controller 'telepathy' "
                "(expected some of force_reflecting, position_position, four_channel, virtual_coupling)"},
        Refusal{"stability_map.controllers=four_channel, four_channel",
                "stability_map.controllers: four_channel, four_channel: names the controller 'four_channel' twice"},
        Refusal{"stability_map.controllers=force_reflecting,,four_channel",
                "must be a comma-separated list of controller names without empty entries"},
        Refusal{"stability_map.force_scale_max=1e6",
                "stability_map.force_scale_max: 1e6: must be >= stability_map.force_scale_min"},
        Refusal{"stability_map.position_scale_max=1e-7",
                "stability_map.position_scale_max: 1e-7: must be >= stability_map.position_scale_min"},
        Refusal{"stability_map.force_scale_count=101", "stability_map.force_scale_count: 101: must be <= 100"},
        Refusal{"stability_map.position_scale_count=0", "stability_map.position_scale_count"},
        Refusal{"stability_map.duration=0 s", "stability_map.duration"},
        Refusal{"stability_map.passivity_tolerance=-1 uJ", "stability_map.passivity_tolerance"},
        Refusal{"slave.force_control.damping=0 N*s/m", "--set: slave.force_control.damping: 0 N*s/m: must be > 0"},
        Refusal{"slave.force_control.max_force=2 m",
                "--set: slave.force_control.max_force: 2 m: is a length (m); expected a force (N)"},
        Refusal{"run.duration=2 s",
                "run.duration: 2 s: must be auto for experiment.kind = stability_map (stability_map.duration sets "
                "each cell's duration)"}));

}  // namespace
}  // namespace nanoteleop::runner
