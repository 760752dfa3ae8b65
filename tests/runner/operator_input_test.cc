// operator.input (docs/operator_input.md): a teleoperation run driven by a hand-force CSV, reproduced by `replay`,
// and the refusals of a malformed file naming the file, row and column.
#include <gtest/gtest.h>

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
  std::string CsvPath() const { return (root_ / "in" / "hand.csv").lexically_normal().string(); }
};

constexpr const char* kPress =
    "# a press and release\n"
    "time_s,hand_force_x_N,hand_force_y_N,hand_force_z_N\n"
    "0,0,0,0\n"
    "0.5,0.01,0,-0.06\n"
    "1.0,0,0,0.02\n";

TEST_F(OperatorInputTest, TheFileDrivesTheHandleAndReplayReproducesTheRun) {
  Run(ScenarioWithInput(kPress), "run");
  const RunResult run = RunExperimentInMemory(ScenarioWithInput(kPress), RunOptions{});
  // Ticks at n·T for n = 0…1000 (the last row at 1 s included), linearly interpolated: tick 250 is at 0.25 s.
  ASSERT_EQ(run.log.rows(), 1001u);
  const auto drive_z = *run.log.Numbers("operator_drive_force_z_N");
  const auto drive_x = *run.log.Numbers("operator_drive_force_x_N");
  EXPECT_DOUBLE_EQ(drive_z[250], -0.03);
  EXPECT_DOUBLE_EQ(drive_x[250], 0.005);
  EXPECT_DOUBLE_EQ(drive_z[750], -0.02);
  EXPECT_DOUBLE_EQ(drive_z[1000], 0.02);
  const ReplayReport report = ReplayExperiment((root_ / "run").string());
  EXPECT_TRUE(report.match) << report.message;
  EXPECT_EQ(report.rows_compared, 1001);
  EXPECT_EQ(report.input, "re-simulated from the logged operator input");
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
                ": has no column hand_force_y_N (columns: time_s, hand_force_x_N, hand_force_z_N; needs time_s, "
                "hand_force_x_N, hand_force_y_N, hand_force_z_N)");
  // Two rows whose last time would make a drive table of 1e12 ticks are refused before any allocation.
  EXPECT_EQ(RefusalOf(header + "0,0,0,0\n1e9,0,0,0\n"),
            (root_ / "in" / "touch.yaml").string() + ":4: " + prefix +
                ": its last time_s (1e+09 s) gives more than 1e8 ticks at loop.rate; shorten the file or lower "
                "loop.rate");
}

}  // namespace
}  // namespace nanoteleop::runner
