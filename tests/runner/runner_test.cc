// RunExperiment: output files, byte-identical reruns, replay match and mismatch, interrupted and killed runs,
// and that nothing already written is overwritten without --force.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "runner/log_writer.h"
#include "runner/runner.h"
#include "runner/sweep.h"
#include "runner/teleoperation.h"
#include "tests/runner/run_directory_test.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

long CountLines(const std::string& text) {
  long lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

config::Scenario ShortScenario() { return test_support::ShortForceCurve(); }

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("runner_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string Dir(const std::string& name) const { return (root_ / name).string(); }
  fs::path root_;
};

TEST_F(RunnerTest, WritesLogSummaryAndResolvedScenario) {
  RunOptions options;
  options.out_dir = Dir("a");
  options.scenario_file = "short.yaml";
  const RunResult result = RunExperiment(ShortScenario(), options);
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_FALSE(result.interrupted);
  const std::string log = ReadFile(fs::path(options.out_dir) / "log.csv");
  EXPECT_EQ(log.substr(0, log.find('\n')),
            "sequence,time_s,piezo_position_m,deflection_m,gap_m,force_N,tip_sample_force_N,segment");
  EXPECT_EQ(CountLines(log), result.rows + 1);
  EXPECT_GT(result.rows, 1000);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(fs::path(options.out_dir) / "summary.json"));
  for (const char* key : {"jump_in_piezo_position_m", "jump_in_gap_m", "pull_off_force_N", "adhesion_energy_J",
                          "max_indentation_m", "nanoteleop_version", "git_revision", "seed", "wall_time_s",
                          "real_time_factor", "scenario_file", "interrupted"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["interrupted"], false);
  EXPECT_EQ(summary["pull_off_status"], "released");
  EXPECT_EQ(summary["pull_off_branch_end"], "kink");
  EXPECT_EQ(summary["scenario_file"], "short.yaml");
  EXPECT_EQ(summary["seed"], 1);
  EXPECT_EQ(summary["log_rows"], result.rows);
  EXPECT_FALSE(fs::exists(fs::path(options.out_dir) / "summary.json.partial"));
  // The resolved scenario reloads to the same scenario.
  config::Scenario reloaded(config::ScenarioSchema());
  reloaded.LoadYamlFile((fs::path(options.out_dir) / "scenario.resolved.yaml").string());
  EXPECT_EQ(reloaded.ToYaml(), ShortScenario().ToYaml());
}

// Issue 11: the d ≪ R electrostatic law used beyond d = R/5 is warned once per run, decided from the run's own gap
// range: the largest gap_m of log.csv (every tick logged) is the gap the warning names. R = 60 nm (R/5 = 12 nm),
// retraction to 140 nm: one warning in summary.json `warnings`; none for the exact series or with electrostatics off.
TEST_F(RunnerTest, WarnsOnceWhenTheProximityElectrostaticLawLeavesItsValidity) {
  const auto run = [&](const std::string& name, const std::string& model, bool enabled) {
    config::Scenario scenario = ShortScenario();
    scenario.ApplySet("tip.radius=60 nm");
    scenario.ApplySet(std::string("interaction.electrostatic.enabled=") + (enabled ? "true" : "false"));
    scenario.ApplySet("interaction.electrostatic.bias=0.5 V");
    scenario.ApplySet("interaction.electrostatic.model=" + model);
    RunOptions options;
    options.out_dir = Dir(name);
    const RunResult result = RunExperiment(scenario, options);
    EXPECT_TRUE(result.ok) << result.message;
    return std::make_pair(result, nlohmann::json::parse(ReadFile(fs::path(options.out_dir) / "summary.json")));
  };
  const auto [proximity, summary] = run("proximity", "sphere_plane", true);
  ASSERT_EQ(summary["warnings"].size(), 1u) << summary.dump();
  const std::string warning = summary["warnings"][0];
  EXPECT_THAT(warning, ::testing::HasSubstr("the electrostatic model sphere_plane"));
  EXPECT_THAT(warning, ::testing::HasSubstr("beyond R/5 = 12 nm for R = 60 nm"));
  EXPECT_EQ(proximity.warnings, std::vector<std::string>{warning});
  // The gap it names is the largest gap the run logged.
  std::istringstream log(ReadFile(fs::path(Dir("proximity")) / "log.csv"));
  std::string line;
  std::getline(log, line);
  double max_gap = -1.0;
  while (std::getline(log, line)) {
    std::stringstream fields(line);
    std::string field;
    for (int column = 0; column <= 4; ++column) std::getline(fields, field, ',');
    max_gap = std::max(max_gap, std::stod(field));
  }
  ASSERT_TRUE(proximity.max_gap_m.has_value());
  EXPECT_NEAR(*proximity.max_gap_m, max_gap, 1e-11 * max_gap);  // the log prints 12 significant digits
  EXPECT_THAT(warning, ::testing::HasSubstr("up to a gap of " + common::FormatQuantity(*proximity.max_gap_m, "m")));
  EXPECT_TRUE(run("exact", "sphere_plane_exact", true).second["warnings"].empty());
  EXPECT_TRUE(run("off", "sphere_plane", false).second["warnings"].empty());
}

// The same warning from the teleoperation loop (runner/session_loop.h tracks the gap of every tick): the reference
// touch starts the tip a few nm above the sample, beyond R/5 = 3 nm of a 15 nm tip; 0.3 s of it suffice.
TEST_F(RunnerTest, TeleoperationWarnsFromTheGapsOfItsTicks) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/teleoperated_touch.yaml");
  scenario.ApplySet("run.duration=0.3 s");
  scenario.ApplySet("tip.radius=15 nm");
  scenario.ApplySet("interaction.electrostatic.enabled=true");
  scenario.ApplySet("interaction.electrostatic.bias=0.2 V");
  RunOptions options;
  options.out_dir = Dir("touch");
  const RunResult result = RunExperiment(scenario, options);
  ASSERT_TRUE(result.ok) << result.message;
  ASSERT_TRUE(result.max_gap_m.has_value());
  EXPECT_GT(*result.max_gap_m, 3e-9);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(fs::path(options.out_dir) / "summary.json"));
  ASSERT_EQ(summary["warnings"].size(), 1u) << summary.dump();
  EXPECT_THAT(std::string(summary["warnings"][0]), HasSubstr("beyond R/5 = 3 nm for R = 15 nm"));
}

// The auto values stay auto (they reproduce the run) and carry what they resolved to as a comment: the default
// lever (0.2 N/m, 13 kHz), the geometric-mean Hamaker constant of Si/SiO₂ (6.5e-20 J both) and W = A/(12π a0²).
TEST_F(RunnerTest, ResolvedScenarioShowsWhatAutoValuesResolvedTo) {
  RunOptions options;
  options.out_dir = Dir("a");
  ASSERT_TRUE(RunExperiment(ShortScenario(), options).ok);
  const std::string yaml = ReadFile(fs::path(options.out_dir) / "scenario.resolved.yaml");
  EXPECT_THAT(yaml, HasSubstr("stiffness: auto  # = 0.2 N/m\n"));
  EXPECT_THAT(yaml, HasSubstr("resonance_frequency: auto  # = 13 kHz\n"));
  EXPECT_THAT(yaml, HasSubstr("hamaker_constant: auto  # = 6.5e-20 J\n"));
  EXPECT_THAT(yaml, HasSubstr("work_of_adhesion: auto  # = 0.0633"));
  EXPECT_THAT(yaml, HasSubstr("trigger_force: auto  # = no trigger\n"));
  EXPECT_THAT(yaml, HasSubstr("radius: auto  # = flat sample\n"));
}

TEST_F(RunnerTest, SameScenarioAndSeedGiveByteIdenticalLogs) {
  RunOptions a;
  a.out_dir = Dir("a");
  RunOptions b;
  b.out_dir = Dir("b");
  b.seed = 1;  // the same seed given the other way
  RunExperiment(ShortScenario(), a);
  RunExperiment(ShortScenario(), b);
  const std::string log_a = ReadFile(fs::path(a.out_dir) / "log.csv");
  EXPECT_FALSE(log_a.empty());
  EXPECT_EQ(log_a, ReadFile(fs::path(b.out_dir) / "log.csv"));
}

TEST_F(RunnerTest, SeedOverrideIsRecorded) {
  RunOptions options;
  options.out_dir = Dir("a");
  options.seed = 42;
  RunExperiment(ShortScenario(), options);
  EXPECT_THAT(ReadFile(fs::path(options.out_dir) / "scenario.resolved.yaml"), HasSubstr("seed: 42"));
  EXPECT_EQ(nlohmann::json::parse(ReadFile(fs::path(options.out_dir) / "summary.json"))["seed"], 42);
}

TEST_F(RunnerTest, LoggingEveryKeepsEveryNthTick) {
  config::Scenario scenario = ShortScenario();
  scenario.ApplySet("logging.every=10");
  RunOptions options;
  options.out_dir = Dir("a");
  const RunResult result = RunExperiment(scenario, options);
  std::ifstream in(fs::path(options.out_dir) / "log.csv");
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(first.substr(0, 2), "0,");
  EXPECT_EQ(second.substr(0, 3), "10,");
  RunOptions all;
  all.out_dir = Dir("b");
  const RunResult every = RunExperiment(ShortScenario(), all);
  EXPECT_EQ(result.rows, (every.rows + 9) / 10);
}

TEST_F(RunnerTest, ReplayMatchesAnUntouchedRun) {
  RunOptions options;
  options.out_dir = Dir("a");
  RunExperiment(ShortScenario(), options);
  const ReplayReport report = ReplayExperiment(options.out_dir);
  EXPECT_TRUE(report.match) << report.message;
  EXPECT_GT(report.rows_compared, 1000);
  EXPECT_EQ(report.first_mismatch_row, -1);
}

// Replaces field `column` (0-based) of data row `row` of the log and returns the field it replaced.
std::string EditLogField(const fs::path& log_path, int row, std::size_t column, const std::string& text) {
  std::stringstream in(ReadFile(log_path));
  std::string edited, replaced;
  int line_number = 0;
  for (std::string line; std::getline(in, line); ++line_number) {
    if (line_number == row) {
      std::vector<std::string> fields;
      std::stringstream stream(line);
      for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
      replaced = fields.at(column);
      fields[column] = text;
      line.clear();
      for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
    }
    edited += line + "\n";
  }
  std::ofstream(log_path, std::ios::binary | std::ios::trunc) << edited;
  return replaced;
}

// An edited number (gap_m of row 500) and an edited text (segment of row 300: approach → retract) are named with
// their row, column and both texts, the replayed one as the run log formats it.
TEST_F(RunnerTest, ReplayFindsTheFirstEditedValue) {
  RunOptions options;
  options.out_dir = Dir("a");
  RunExperiment(ShortScenario(), options);
  const fs::path log_path = fs::path(options.out_dir) / "log.csv";
  const std::string gap = EditLogField(log_path, 500, 4, "1.23456789e-09");
  ReplayReport report = ReplayExperiment(options.out_dir);
  EXPECT_FALSE(report.match);
  EXPECT_EQ(report.first_mismatch_row, 500);
  EXPECT_EQ(report.column, "gap_m");
  EXPECT_EQ(report.logged, "1.23456789e-09");
  EXPECT_EQ(report.replayed, gap);
  EXPECT_THAT(report.message, HasSubstr("row 500, column gap_m"));

  EditLogField(log_path, 500, 4, gap);
  EXPECT_EQ(EditLogField(log_path, 300, 7, "retract"), "approach");
  report = ReplayExperiment(options.out_dir);
  EXPECT_EQ(report.first_mismatch_row, 300);
  EXPECT_EQ(report.column, "segment");
  EXPECT_THAT(report.message, HasSubstr("row 300, column segment: logged retract, replayed approach"));
}

TEST_F(RunnerTest, ReplayDetectsATruncatedCompleteLog) {
  RunOptions options;
  options.out_dir = Dir("a");
  RunExperiment(ShortScenario(), options);
  const fs::path log_path = fs::path(options.out_dir) / "log.csv";
  std::string log = ReadFile(log_path);
  log.resize(log.rfind('\n', log.size() - 2) + 1);  // drop the last row
  std::ofstream(log_path, std::ios::binary | std::ios::trunc) << log;
  const ReplayReport report = ReplayExperiment(options.out_dir);
  EXPECT_FALSE(report.match);
  EXPECT_EQ(report.logged, "<missing>");
}

TEST_F(RunnerTest, StopFlagEndsTheRunCleanlyWithAReadableLogAndAnInterruptedSummary) {
  std::atomic<bool> stop{false};
  RunOptions options;
  options.out_dir = Dir("a");
  options.stop = &stop;
  options.progress = [&stop](double fraction) {
    if (fraction > 0.3) stop.store(true);  // what the SIGINT handler does
  };
  const RunResult result = RunExperiment(ShortScenario(), options);
  EXPECT_TRUE(result.interrupted);
  const std::string log = ReadFile(fs::path(options.out_dir) / "log.csv");
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n');
  EXPECT_EQ(CountLines(log), result.rows + 1);
  EXPECT_GT(result.rows, 100);
  EXPECT_LT(result.rows, 2000);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(fs::path(options.out_dir) / "summary.json"));
  EXPECT_EQ(summary["interrupted"], true);
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_EQ(summary["pull_off_status"], "interrupted");
  EXPECT_TRUE(summary["pull_off_piezo_position_m"].is_null());
  // The interrupted prefix replays.
  const ReplayReport report = ReplayExperiment(options.out_dir);
  EXPECT_TRUE(report.match) << report.message;
  EXPECT_EQ(report.rows_compared, result.rows);
}

TEST_F(RunnerTest, AKilledWritersLogEndsAtItsLastFlushedBlock) {
  const fs::path path = root_ / "log.csv";
  static constexpr LogColumn kColumns[] = {{"sequence", "", LogColumnKind::kInteger},
                                           {"x_m", "m", LogColumnKind::kReal}};
  RunLog log(kColumns);
  auto* writer = new LogWriter(log, path.string(), 100, /*keep_rows=*/true, 250);
  for (int i = 0; i < 250; ++i) {
    log.AppendRow().Integer(i).Real(2.0 * i);
    writer->RowAppended();
  }
  // The process "dies" here: what is on disk is what a reader of a killed run sees.
  const std::string on_disk = ReadFile(path);
  EXPECT_EQ(CountLines(on_disk), 1 + 200);
  EXPECT_EQ(on_disk.back(), '\n');
  EXPECT_THAT(on_disk, HasSubstr("\n199,398\n"));
  writer->Finish();
  delete writer;
  EXPECT_EQ(CountLines(ReadFile(path)), 1 + 250);
}

TEST_F(RunnerTest, RefusesANonEmptyOutDirAndKeepsItsLog) {
  RunOptions options;
  options.out_dir = Dir("a");
  RunExperiment(ShortScenario(), options);
  const std::string before = ReadFile(fs::path(options.out_dir) / "log.csv");
  config::Scenario other = ShortScenario();
  other.ApplySet("tip.radius=10 nm");
  try {
    RunExperiment(other, options);
    ADD_FAILURE() << "expected a refusal";
  } catch (const common::IoError& error) {
    EXPECT_THAT(error.what(), HasSubstr("exists and is not empty; nothing was written"));
  }
  EXPECT_EQ(ReadFile(fs::path(options.out_dir) / "log.csv"), before);
  options.force = true;
  RunExperiment(other, options);
  EXPECT_NE(ReadFile(fs::path(options.out_dir) / "log.csv"), before);
}

TEST_F(RunnerTest, ABadScenarioWritesNothing) {
  config::Scenario scenario = ShortScenario();
  scenario.ApplySet("force_curve.end=40 nm");  // above start
  RunOptions options;
  options.out_dir = Dir("a");
  EXPECT_THROW(RunExperiment(scenario, options), config::ScenarioError);
  EXPECT_FALSE(fs::exists(options.out_dir));
}

TEST_F(RunnerTest, SweepTableHasOneRowPerPointAndOneColumnPerValue) {
  std::vector<SweepAxis> axes = {ParseVary(config::ScenarioSchema(), "tip.radius=10 nm:20 nm:2"),
                                 ParseVary(config::ScenarioSchema(), "environment.relative_humidity=20%:60%:3")};
  SweepOptions options;
  options.out_dir = Dir("sweep");
  options.jobs = 2;
  const SweepResult sweep = RunSweep(ShortScenario(), axes, options);
  EXPECT_EQ(sweep.failed, 0);
  ASSERT_EQ(sweep.rows.size(), 6u);
  ASSERT_GE(sweep.columns.size(), 2u + 7u);
  EXPECT_EQ(sweep.columns[0], "tip.radius_m");
  EXPECT_EQ(sweep.columns[1], "environment.relative_humidity_1");
  EXPECT_EQ(sweep.columns[5], "pull_off_force_N");
  // Product order, last axis fastest.
  EXPECT_DOUBLE_EQ(*sweep.rows[0][0], 10e-9);
  EXPECT_DOUBLE_EQ(*sweep.rows[1][1], 0.4);
  EXPECT_DOUBLE_EQ(*sweep.rows[3][0], 20e-9);
  const std::string csv = ReadFile(fs::path(options.out_dir) / "sweep.csv");
  EXPECT_EQ(CountLines(csv), 7);
  EXPECT_EQ(csv.substr(0, csv.find(',')), "tip.radius_m");
  // Each point is a full run, byte-identical to the same run made alone.
  config::Scenario alone = ShortScenario();
  alone.ApplySet("tip.radius=" + axes[0].texts[1]);
  alone.ApplySet("environment.relative_humidity=" + axes[1].texts[2]);
  RunOptions run;
  run.out_dir = Dir("alone");
  RunExperiment(alone, run);
  EXPECT_EQ(ReadFile(fs::path(run.out_dir) / "log.csv"), ReadFile(fs::path(options.out_dir) / "run_0005" / "log.csv"));
  // Pull-off grows with the radius (both terms ∝ R).
  EXPECT_GT(*sweep.rows[3][5], 1.5 * *sweep.rows[0][5]);
}

TEST_F(RunnerTest, SweepRefusesABadPointBeforeRunningAnything) {
  std::vector<SweepAxis> axes = {ParseVary(config::ScenarioSchema(), "force_curve.end=-5 nm:40 nm:2")};
  SweepOptions options;
  options.out_dir = Dir("sweep");
  EXPECT_THROW(RunSweep(ShortScenario(), axes, options), config::ScenarioError);
  EXPECT_FALSE(fs::exists(options.out_dir));
}

}  // namespace
}  // namespace nanoteleop::runner
