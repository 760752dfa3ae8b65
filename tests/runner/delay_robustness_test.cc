// experiment.kind = delay_robustness (runner/delay_robustness.h): a small grid on the hard contact where the
// uncontrolled loop goes unstable behind the delay and the passivity controller keeps it bounded, a cell the
// controller does not hold (so bounded_with_control can be false), the status rule on synthetic traces, and the
// refusals of the grid keys.
#include "runner/delay_robustness.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/scenario_schema.h"
#include "runner/runner.h"

namespace nanoteleop::runner {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

config::Scenario HardContactGrid(const std::string& methods, const std::string& delays) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=delay_robustness");
  scenario.ApplySet("delay_robustness.environments=hard_contact");
  scenario.ApplySet("delay_robustness.methods=" + methods);
  scenario.ApplySet("delay_robustness.delays=" + delays);
  scenario.ApplySet("delay_robustness.loss_probabilities=0, 0.1");
  return scenario;
}

struct Cell {
  std::string method;
  double delay_s = 0.0;
  double loss = 0.0;
  std::string status;
  double min_energy_J = 0.0;
  double hand_amplitude_late_m = 0.0;
};

std::vector<Cell> Cells(const RunResult& run) {
  const RunLog& log = run.log;
  const std::size_t method = *log.Find("method");
  const std::size_t status = *log.Find("status");
  std::vector<Cell> cells;
  for (std::size_t row = 0; row < log.rows(); ++row) {
    cells.push_back({std::string(log.Text(method, row)), (*log.Numbers("delay_s"))[row],
                     (*log.Numbers("loss_probability"))[row], std::string(log.Text(status, row)),
                     (*log.Numbers("min_energy_network_J"))[row], (*log.Numbers("hand_amplitude_late_m"))[row]});
  }
  return cells;
}

// Felt stiffness of the hard contact α_f·α_p·k_c = 1e8·1e-6·5 N/m = 500 N/m: inside the coupled bound of the
// undelayed force-reflecting servo (≈ 1.55 kN/m, experiments/stability_map.md), but beyond the delay-independent
// bound of the hand and device, min over ω of |k_h − mω² + jbω| ≈ b·√(k_h/m) ≈ 105 N/m (m = 0.2 kg, b = 2.7 N·s/m,
// k_h = 300 N/m): some delay makes the uncontrolled loop unstable, and 2 × 100 ms of round trip does.
TEST(DelayRobustnessTest, UncontrolledHardContactGoesUnstableBehindTheDelayAndTheControllerKeepsItBounded) {
  const RunResult run = RunExperimentInMemory(HardContactGrid("observer, one_port", "0 ms, 100 ms"), {});
  ASSERT_TRUE(run.ok) << run.message;
  const std::vector<Cell> cells = Cells(run);
  ASSERT_EQ(cells.size(), 8u);
  int unstable_observer = 0;
  for (const Cell& c : cells) {
    SCOPED_TRACE(c.method + " " + std::to_string(c.delay_s) + " s, loss " + std::to_string(c.loss));
    if (c.delay_s == 0.0 || c.method == "one_port") {
      EXPECT_EQ(c.status, "stable");
      EXPECT_LT(c.hand_amplitude_late_m, 0.5e-3);  // the amplitude floor
    } else {
      EXPECT_EQ(c.status, "unstable");
      EXPECT_LT(c.min_energy_J, -2e-3);  // beyond ε: the network produced energy
      EXPECT_GT(c.hand_amplitude_late_m, 2e-3);  // an oscillation of millimetres that does not die out
      ++unstable_observer;
    }
  }
  EXPECT_EQ(unstable_observer, 2);
  const nlohmann::json summary = nlohmann::json::parse(run.summary_json);
  EXPECT_EQ(summary["bounded_with_control"], true);
  EXPECT_EQ(summary["unstable_without_control_cells"], 2);
  EXPECT_TRUE(summary["failures"].empty());
  EXPECT_EQ(summary["methods"]["observer"]["unstable_cells"], 2);
  EXPECT_EQ(summary["methods"]["observer"]["all_bounded"], false);
  EXPECT_EQ(summary["methods"]["one_port"]["stable_cells"], 4);
  EXPECT_EQ(summary["methods"]["one_port"]["controlled"], true);
  EXPECT_EQ(summary["bounded_with_control_methods"], nlohmann::json::array({"one_port"}));  // no delayed-channel one
  EXPECT_EQ(summary["energy_source"], "energy_network");
}

// With a delayed-channel method in the grid the claim is judged on it alone: the one-port controller failing at
// 400 ms is listed in failures but does not make bounded_with_control false while two_port holds.
TEST(DelayRobustnessTest, BoundedWithControlIsJudgedOnTheDelayedChannelMethods) {
  config::Scenario scenario = HardContactGrid("observer, one_port, two_port", "400 ms");
  scenario.ApplySet("delay_robustness.loss_probabilities=0");
  const RunResult run = RunExperimentInMemory(scenario, {});
  ASSERT_TRUE(run.ok) << run.message;
  const nlohmann::json summary = nlohmann::json::parse(run.summary_json);
  EXPECT_EQ(summary["bounded_with_control"], true);
  EXPECT_EQ(summary["bounded_with_control_methods"], nlohmann::json::array({"two_port"}));
  EXPECT_EQ(summary["unstable_without_control_cells"], 1);
  ASSERT_EQ(summary["failures"].size(), 1u);
  EXPECT_EQ(summary["failures"][0]["method"], "one_port");
  EXPECT_EQ(summary["methods"]["two_port"]["all_bounded"], true);
}

// 400 ms one way: the one-port controller on the master, which sees the slave's power 400 ms late, lets the hard
// contact's oscillation grow (experiments/delay_robustness.md): the check reports it.
TEST(DelayRobustnessTest, AControlledCellThatGrowsMakesBoundedWithControlFalseAndIsListed) {
  config::Scenario scenario = HardContactGrid("one_port", "400 ms");
  scenario.ApplySet("delay_robustness.loss_probabilities=0");
  const RunResult run = RunExperimentInMemory(scenario, {});
  ASSERT_TRUE(run.ok) << run.message;
  const nlohmann::json summary = nlohmann::json::parse(run.summary_json);
  EXPECT_EQ(summary["bounded_with_control"], false);
  ASSERT_EQ(summary["failures"].size(), 1u);
  EXPECT_EQ(summary["failures"][0]["environment"], "hard_contact");
  EXPECT_EQ(summary["failures"][0]["method"], "one_port");
  EXPECT_EQ(summary["failures"][0]["delay_s"], 0.4);
  EXPECT_EQ(summary["failures"][0]["status"], "unstable");
}

TEST(DelayRobustnessTest, FreeSpaceAndJumpToContactAreBoundedWithoutControl) {
  config::Scenario scenario = HardContactGrid("observer", "0 ms, 200 ms");
  scenario.ApplySet("delay_robustness.environments=free_space, jump_to_contact");
  const RunResult run = RunExperimentInMemory(scenario, {});
  ASSERT_TRUE(run.ok) << run.message;
  const RunLog& log = run.log;
  const std::size_t environment = *log.Find("environment");
  const std::size_t status = *log.Find("status");
  ASSERT_EQ(log.rows(), 8u);
  for (std::size_t row = 0; row < log.rows(); ++row) {
    const std::string_view env = log.Text(environment, row);
    EXPECT_EQ(log.Text(status, row), "stable") << env << " row " << row;
    // Free space never touches: the tip stays near its 500 nm start (30 nm of stroke); the jump does.
    EXPECT_EQ((*log.Numbers("contact"))[row], env == "free_space" ? 0.0 : 1.0) << env;
  }
}

// The shipped reference map states what experiments/delay_robustness.md says of it.
TEST(DelayRobustnessTest, TheShippedMapShowsWhatItsNoteStates) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/delay_robustness.yaml");
  const RunResult run = RunExperimentInMemory(scenario, {});
  ASSERT_TRUE(run.ok) << run.message;
  const RunLog& log = run.log;
  const std::size_t environment = *log.Find("environment");
  const std::size_t method = *log.Find("method");
  const std::size_t status = *log.Find("status");
  ASSERT_EQ(log.rows(), 360u);
  for (std::size_t row = 0; row < log.rows(); ++row) {
    const std::string_view env = log.Text(environment, row);
    const std::string_view m = log.Text(method, row);
    const double delay = (*log.Numbers("delay_s"))[row];
    const double loss = (*log.Numbers("loss_probability"))[row];
    SCOPED_TRACE(std::string(env) + " " + std::string(m) + " " + std::to_string(delay) + " s, loss " +
                 std::to_string(loss));
    const bool unstable = env == "hard_contact" && (m == "observer" || m == "local_model" ? delay > 0.0
                                                    : m == "one_port"                     ? delay > 0.2
                                                                                          : false);
    EXPECT_EQ(log.Text(status, row), unstable ? "unstable" : "stable");
    if (m == "wave_variables") {
      // The slave's wave energy reservoir keeps every wave cell passive (measured min E_net ≥ −4.6e-6 J).
      EXPECT_GE((*log.Numbers("min_energy_network_J"))[row], -1e-5);
    }
  }
  const nlohmann::json summary = nlohmann::json::parse(run.summary_json);
  // Without passivity control: the observer's and the local model's hard contact at every delay (20 each).
  EXPECT_EQ(summary["unstable_without_control_cells"], 40);
  EXPECT_EQ(summary["bounded_with_control"], true);  // judged on two_port and wave_variables
  EXPECT_EQ(summary["bounded_with_control_methods"], nlohmann::json::array({"two_port", "wave_variables"}));
  // The controlled cells not bounded, on the hard contact: one_port at 400 ms (every loss).
  EXPECT_EQ(summary["failures"].size(), 4u);
  EXPECT_EQ(summary["methods"]["two_port"]["all_bounded"], true);
  EXPECT_EQ(summary["methods"]["wave_variables"]["all_bounded"], true);
  EXPECT_EQ(summary["methods"]["two_port"]["role"], "delayed_channel");
  EXPECT_EQ(summary["methods"]["one_port"]["role"], "one_port_baseline");
  EXPECT_EQ(summary["methods"]["local_model"]["role"], "none");
  EXPECT_EQ(summary["methods"]["local_model"]["controlled"], false);
}

TEST(DelayRobustnessTest, TheSameScenarioGivesTheSameLog) {
  config::Scenario scenario = HardContactGrid("observer", "50 ms");
  const RunResult a = RunExperimentInMemory(scenario, {});
  const RunResult b = RunExperimentInMemory(scenario, {});
  ASSERT_EQ(a.log.rows(), b.log.rows());
  for (const char* column : {"min_energy_network_J", "hand_amplitude_late_m", "max_master_force_N", "commands_lost"}) {
    const auto x = *a.log.Numbers(column);
    const auto y = *b.log.Numbers(column);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], y[i]) << column;
  }
  // The lossy cell lost messages in bursts: some, and the same number again.
  EXPECT_GT((*a.log.Numbers("commands_lost"))[1], 0.0);
}

// --- the status rule on synthetic traces ---

// The amplitude of the hand over a window of a synthetic trace x(t) = A·e^{σt}·sin(2π·f·t) along z (1 kHz).
double WindowAmplitudeOf(double amplitude_m, double sigma_per_s, double t0_s, double t1_s) {
  PositionWindowAmplitude window;
  for (double t = t0_s; t < t1_s; t += 1e-3) {
    window.Add({0.0, 0.0, amplitude_m * std::exp(sigma_per_s * t) * std::sin(2 * kPi * 1.3 * t)});
  }
  return window.amplitude();
}

DelayCellMetrics Trace(double amplitude_m, double sigma_per_s) {
  DelayCellMetrics m;
  m.contact_environment = true;
  m.contact = true;
  // The windows of the defaults: early [2.5 s, 4.5 s), late [8 s, 10 s).
  m.hand_amplitude_early_m = WindowAmplitudeOf(amplitude_m, sigma_per_s, 2.5, 4.5);
  m.hand_amplitude_late_m = WindowAmplitudeOf(amplitude_m, sigma_per_s, 8.0, 10.0);
  return m;
}

constexpr DelayVerdictThresholds kDefaults{2e-3, 0.5e-3, 0.5};

TEST(DelayCellStatusTest, WindowAmplitudeIsHalfThePeakToPeakOfTheLargestAxis) {
  PositionWindowAmplitude window;
  EXPECT_EQ(window.amplitude(), 0.0);
  window.Add({1.0, 5.0, -2.0});
  window.Add({1.5, 5.0, 2.0});
  window.Add({0.5, 5.0, 0.0});
  EXPECT_EQ(window.amplitude(), 2.0);  // z: (2 − (−2))/2; x: 0.5
}

TEST(DelayCellStatusTest, GrowingOscillationIsUnstableAndARingingThatDiesOutIsNot) {
  // Growing: σ = +0.2/s from 1 mm, late/early ≈ e^{0.2·5.5} ≈ 3.
  const DelayCellMetrics growing = Trace(1e-3, 0.2);
  EXPECT_NEAR(*CalcAmplitudeGrowthRatio(growing), std::exp(0.2 * 5.5), 0.1 * std::exp(0.2 * 5.5));
  EXPECT_EQ(CalcDelayCellStatus(growing, kDefaults), DelayCellStatus::kUnstable);
  // Sustained (a limit cycle) of 3 mm: ratio 1 > 0.5, beyond the floor.
  EXPECT_EQ(CalcDelayCellStatus(Trace(3e-3, 0.0), kDefaults), DelayCellStatus::kUnstable);
  // Decaying from 20 mm at σ = −0.5/s: the late window still holds ~1.4 mm (beyond the floor) but only 6 % of the
  // early one: a transient.
  const DelayCellMetrics decaying = Trace(20e-3 * std::exp(0.5 * 2.5), -0.5);
  EXPECT_GT(decaying.hand_amplitude_late_m, 0.5e-3);
  EXPECT_LT(*CalcAmplitudeGrowthRatio(decaying), 0.5);
  EXPECT_EQ(CalcDelayCellStatus(decaying, kDefaults), DelayCellStatus::kStable);
  // A sustained jitter below the floor (0.1 mm, two encoder counts) is the hand at rest.
  EXPECT_EQ(CalcDelayCellStatus(Trace(0.1e-3, 0.0), kDefaults), DelayCellStatus::kStable);
  // Still in the early window, moving in the late one: growth without bound.
  DelayCellMetrics from_rest = Trace(0.0, 0.0);
  from_rest.hand_amplitude_late_m = 1e-3;
  EXPECT_FALSE(CalcAmplitudeGrowthRatio(from_rest));
  EXPECT_EQ(CalcDelayCellStatus(from_rest, kDefaults), DelayCellStatus::kUnstable);
}

TEST(DelayCellStatusTest, EnergyDivergenceContactAndSaturationDecideInThatOrder) {
  DelayCellMetrics m = Trace(0.0, 0.0);
  EXPECT_EQ(CalcDelayCellStatus(m, kDefaults), DelayCellStatus::kStable);
  m.min_energy_J = -1.9e-3;  // a deficit within ε
  EXPECT_EQ(CalcDelayCellStatus(m, kDefaults), DelayCellStatus::kStable);
  m.device_saturated_ticks = 3;
  EXPECT_EQ(CalcDelayCellStatus(m, kDefaults), DelayCellStatus::kSaturated);
  m.min_energy_J = -2.1e-3;  // beyond ε: unstable even though the device clipped
  EXPECT_EQ(CalcDelayCellStatus(m, kDefaults), DelayCellStatus::kUnstable);
  m.finite = false;
  EXPECT_EQ(CalcDelayCellStatus(m, kDefaults), DelayCellStatus::kDiverged);
  DelayCellMetrics untouched = Trace(0.0, 0.0);
  untouched.contact = false;
  EXPECT_EQ(CalcDelayCellStatus(untouched, kDefaults), DelayCellStatus::kNoContact);
  untouched.contact_environment = false;  // free space needs no contact
  EXPECT_EQ(CalcDelayCellStatus(untouched, kDefaults), DelayCellStatus::kStable);
  DelayCellMetrics failed = Trace(0.0, 0.0);
  failed.slave_failed = true;
  EXPECT_EQ(CalcDelayCellStatus(failed, kDefaults), DelayCellStatus::kDiverged);
  EXPECT_EQ(DelayCellStatusName(DelayCellStatus::kNoContact), "no_contact");
}

// --- refusals: the message names the key, the value and the rule ---

struct Refusal {
  std::string set;
  std::string message;
};

class DelayRobustnessRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(DelayRobustnessRefusalTest, NamesKeyValueAndRule) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=delay_robustness");
  scenario.ApplySet(GetParam().set);
  try {
    ValidateExperiment(scenario);
    FAIL() << "accepted " << GetParam().set;
  } catch (const config::ScenarioError& error) {
    EXPECT_THAT(error.what(), HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, DelayRobustnessRefusalTest,
    ::testing::Values(
        Refusal{"delay_robustness.delays=0 ms, 50 ms, 25 ms",
                "--set: delay_robustness.delays: 0 ms, 50 ms, 25 ms: delay 3 (\"25 ms\") must be above the one before "
                "(the list is strictly ascending)"},
        Refusal{"delay_robustness.delays=0 ms, 25 nm",
                "delay_robustness.delays: 0 ms, 25 nm: delay 2 (\"25 nm\") is a length (m); expected a time (s)"},
        Refusal{"delay_robustness.delays=-10 ms, 0 ms", "delay_robustness.delays: -10 ms, 0 ms: delays must be >= 0"},
        Refusal{"delay_robustness.delays=0 ms,, 10 ms",
                "delay_robustness.delays: 0 ms,, 10 ms: must be a comma-separated list of delay values without empty "
                "entries"},
        Refusal{"delay_robustness.loss_probabilities=0, 1",
                "delay_robustness.loss_probabilities: 0, 1: loss probabilities must be in [0, 1)"},
        Refusal{"delay_robustness.loss_burst_length=0.5", "delay_robustness.loss_burst_length: 0.5: must be >= 1"},
        Refusal{"delay_robustness.loss_probabilities=0, 0.9",
                "delay_robustness.loss_burst_length: 5: must be 1 or >= p/(1 - p) = 9 for the "
                "largest of delay_robustness.loss_probabilities"},
        Refusal{"delay_robustness.environments=free_space, vacuum",
                "delay_robustness.environments: free_space, vacuum: names an unknown environment 'vacuum' (expected "
                "some of free_space, hard_contact, jump_to_contact)"},
        Refusal{"delay_robustness.methods=observer, observer",
                "delay_robustness.methods: observer, observer: names the method 'observer' twice"},
        Refusal{"delay_robustness.methods=", "delay_robustness.methods: (empty): must name at least one method"},
        Refusal{"delay_robustness.duration=5 s",
                "delay_robustness.duration: 5 s: must be >= 2.5 s + 2·delay_robustness.window (2 s)"},
        Refusal{"passivity.method=one_port",
                "passivity.method: one_port: must be observer (the default) for experiment.kind = delay_robustness "
                "(delay_robustness.methods sets each cell's)"},
        Refusal{"controller.force_feedback=local_model",
                "controller.force_feedback: local_model: must be measured (the default) for experiment.kind = "
                "delay_robustness (the method local_model sets it in its cells)"},
        Refusal{"run.duration=5 s", "run.duration: 5 s: must be auto for experiment.kind = delay_robustness"},
        Refusal{"link.feedback.delay=10 ms",
                "link.feedback.delay: 10 ms: must be auto for experiment.kind = delay_robustness (the grid sets "
                "link.delay of both directions in every cell)"},
        Refusal{"stability_map.duration=2 s",
                "stability_map.duration: 2 s: is not used by experiment.kind = delay_robustness: it is a key of "
                "stability_map"}));

}  // namespace
}  // namespace nanoteleop::runner
