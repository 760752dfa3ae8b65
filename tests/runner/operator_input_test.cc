// operator.input (docs/operator_input.md): a teleoperation run driven by a hand-force CSV, reproduced by `replay`,
// and the refusals of a malformed file naming the file, row and column.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/scenario.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"
#include "tests/runner/run_directory_test.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;

class OperatorInputTest : public test_support::RunDirectoryTest {
 protected:
  // Writes `csv` next to a scenario that names it relatively and loads that scenario.
  config::Scenario ScenarioWithInput(const std::string& csv) {
    fs::create_directories(root_ / "in");
    std::ofstream(root_ / "in" / "hand.csv") << csv;
    const fs::path yaml = root_ / "in" / "touch.yaml";
    std::ofstream(yaml) << "experiment:\n  kind: teleoperation\noperator:\n  input: hand.csv\n";
    config::Scenario scenario(config::ScenarioSchema());
    scenario.LoadYamlFile(yaml.string());
    return scenario;
  }
  std::string RefusalOf(const std::string& csv) {
    try {
      ValidateExperiment(ScenarioWithInput(csv));
    } catch (const config::ScenarioError& error) {
      return error.what();
    }
    return "";
  }
  // Runs the scenario of `csv` into the run directory "run" and returns the same run in memory.
  RunResult RunWithInput(const std::string& csv) {
    Run(ScenarioWithInput(csv), "run");
    return RunExperimentInMemory(ScenarioWithInput(csv), RunOptions{});
  }
  // `replay` of the run directory re-simulates it from its logged operator input, row for row.
  void ExpectReplayMatches(long rows) {
    const ReplayReport report = ReplayExperiment((root_ / "run").string());
    EXPECT_TRUE(report.match) << report.message;
    EXPECT_EQ(report.rows_compared, rows);
    EXPECT_EQ(report.input, "re-simulated from the logged operator input");
  }
  std::string CsvPath() const { return (root_ / "in" / "hand.csv").lexically_normal().string(); }
};

constexpr const char* kPress =
    "# a press and release\n"
    "time_s,hand_force_x_N,hand_force_y_N,hand_force_z_N\n"
    "0,0,0,0\n"
    "0.5,0.01,0,-0.06\n"
    "1.0,0,0,0.02\n";

TEST_F(OperatorInputTest, TheFileDrivesTheHandleAndReplayReproducesTheRun) {
  const RunResult run = RunWithInput(kPress);
  // Ticks at n·T for n = 0…1000 (the last row at 1 s included), linearly interpolated: tick 250 is at 0.25 s.
  ASSERT_EQ(run.log.rows(), 1001u);
  const auto drive_z = *run.log.Numbers("operator_drive_force_z_N");
  const auto drive_x = *run.log.Numbers("operator_drive_force_x_N");
  EXPECT_DOUBLE_EQ(drive_z[250], -0.03);
  EXPECT_DOUBLE_EQ(drive_x[250], 0.005);
  EXPECT_DOUBLE_EQ(drive_z[750], -0.02);
  EXPECT_DOUBLE_EQ(drive_z[1000], 0.02);
  ExpectReplayMatches(1001);
}

// A hand trajectory: from the start 3 cm above the base, 6 mm down in 1 s — past the surface, which the default
// anchor (stage 5 nm above it, α_p = 1e-6) puts 5 mm below the start — a hold, back up and a hold. The operator model
// follows it as its intention, so the handle tracks it, the tip touches, and replay reproduces the run.
constexpr const char* kTrajectory =
    "time_s,hand_position_x_m,hand_position_y_m,hand_position_z_m\n"
    "0,0,0,0.030\n"
    "0.25,0,0,0.0295\n"
    "0.5,0,0,0.0275\n"
    "0.75,0,0,0.0255\n"
    "1.0,0,0,0.0245\n"
    "1.5,0,0,0.0245\n"
    "2.0,0,0,0.028\n"
    "2.5,0,0,0.030\n"
    "3.0,0,0,0.030\n";

TEST_F(OperatorInputTest, AHandTrajectoryIsTheOperatorsIntention) {
  const RunResult run = RunWithInput(kTrajectory);
  ASSERT_EQ(run.log.rows(), 3001u);  // the run ends with the tick at the last row's time
  const auto time = *run.log.Numbers("time_s");
  const auto z = *run.log.Numbers("master_position_m");
  // At the start and after the hold the handle is where the file says, to within the operator's tracking error
  // (its arm stiffness and the device's damping lag the intention by ~0.1 mm on these slow moves; bound 0.3 mm).
  EXPECT_NEAR(z[0], 0.030, 1e-4);
  EXPECT_DOUBLE_EQ(time[1399], 1.4);  // row n ends tick n: t = (n + 1)·T
  EXPECT_NEAR(z[1399], 0.0245, 3e-4);  // in the hold at the bottom
  EXPECT_NEAR(z[3000], 0.030, 3e-4);   // in the hold at the top
  const auto contact = *run.log.Numbers("contact_state");
  EXPECT_GT(*std::max_element(contact.begin(), contact.end()), 0.0);  // the tip reached the sample
  ExpectReplayMatches(3001);
}

TEST_F(OperatorInputTest, AMalformedFileIsRefusedNamingTheFileRowAndColumn) {
  const std::string prefix = "operator.input: " + CsvPath() + ": " + CsvPath();
  const std::string header = "time_s,hand_force_x_N,hand_force_y_N,hand_force_z_N\n";
  EXPECT_EQ(RefusalOf(header + "0,0,0,0\n0.5,0,0,oops\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix + " row 2: hand_force_z_N must be a finite number");
  EXPECT_EQ(RefusalOf(header + "0,0,0,0\n0.5,0,0,0\n0.5,0,0,0\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix + " row 3: time_s must increase from row to row");
  EXPECT_EQ(RefusalOf("time_s,hand_force_x_N,hand_force_z_N\n0,0,0\n1,0,0\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix +
                ": has no column hand_force_y_N (columns: time_s, hand_force_x_N, hand_force_z_N; needs time_s and "
                "either hand_force_x_N, hand_force_y_N, hand_force_z_N or hand_position_x_m, hand_position_y_m, "
                "hand_position_z_m)");
  EXPECT_EQ(RefusalOf("time_s,hand_force_z_N,hand_position_z_m\n0,0,0\n1,0,0\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix +
                ": has both hand force and hand position columns (columns: time_s, hand_force_z_N, "
                "hand_position_z_m); give one of them");
  EXPECT_EQ(RefusalOf("time_s,hand_position_x_m,hand_position_y_m,hand_position_z_m\n0,0,0,0.03\n1,0,inf,0.03\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix + " row 2: hand_position_y_m must be a finite number");
  // Two rows whose last time would make a drive table of 1e12 ticks are refused before any allocation.
  EXPECT_EQ(RefusalOf(header + "0,0,0,0\n1e9,0,0,0\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix +
                ": its last time_s (1e+09 s) gives more than 1e8 ticks at loop.rate; shorten the file or lower "
                "loop.rate");
}

}  // namespace
}  // namespace nanoteleop::runner
