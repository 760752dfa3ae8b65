// RunLog (runner/run_log.h) and its writer: the text of each column kind, the header, the memory of a run equal
// to its file, the file of a running experiment always ending with a complete line, and an in-memory run that
// creates nothing (replay against an edited log: runner_test.cc).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario_schema.h"
#include "runner/log_writer.h"
#include "runner/run_log.h"
#include "runner/runner.h"
#include "tests/runner/run_directory_test.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;

constexpr LogColumn kColumns[] = {
    {"sequence", "", LogColumnKind::kInteger},
    {"force_N", "N", LogColumnKind::kReal},
    {"drive_N", "N", LogColumnKind::kExactReal},
    {"segment", "", LogColumnKind::kText},
    {"deficit_time_s", "s", LogColumnKind::kOptionalReal},
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string LineOf(const RunLog& log, std::size_t row) {
  std::string line;
  log.AppendLine(line, row);
  return line;
}

using test_support::ShortForceCurve;

// The reference touch shortened to 0.3 s (300 ticks at 1 kHz).
config::Scenario ShortTouch() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/teleoperated_touch.yaml");
  scenario.ApplySet("run.duration=0.3 s");
  return scenario;
}

class RunLogTest : public test_support::RunDirectoryTest {
 protected:
  void SetUp() override {
    RunDirectoryTest::SetUp();
    fs::create_directories(root_);
  }
};

// Hand-written lines: %lld, %.12g, %.17g, the text as given, an empty field for an absent optional value.
TEST_F(RunLogTest, FormatsEachColumnKindAsDocumented) {
  RunLog log(kColumns);
  EXPECT_EQ(log.Header(), "sequence,force_N,drive_N,segment,deficit_time_s");
  ASSERT_EQ(log.columns().size(), 5u);
  EXPECT_EQ(log.columns()[1].unit, "N");
  EXPECT_EQ(log.columns()[4].unit, "s");
  EXPECT_EQ(log.columns()[0].unit, "");
  log.AppendRow().Integer(0).Real(0.1).Real(0.1).Text("approach").Optional(std::nullopt);
  log.AppendRow().Integer(12345678901LL).Real(-1.0 / 3.0).Real(-1.0 / 3.0).Text("retract").Optional(2.5e-3);
  log.AppendRow().Integer(-7).Real(1e-300).Real(0.0).Text("approach").Optional(1.0 / 3.0);
  ASSERT_EQ(log.rows(), 3u);
  EXPECT_EQ(LineOf(log, 0), "0,0.1,0.10000000000000001,approach,\n");
  EXPECT_EQ(LineOf(log, 1), "12345678901,-0.333333333333,-0.33333333333333331,retract,0.0025\n");
  EXPECT_EQ(LineOf(log, 2), "-7,1e-300,0,approach,0.333333333333\n");
  std::string field;
  log.AppendField(field, 3, 1);
  EXPECT_EQ(field, "retract");
}

// The memory holds the values exactly (not their text), and a text column's labels.
TEST_F(RunLogTest, ColumnsByNameGiveTheExactDoubles) {
  RunLog log(kColumns);
  log.AppendRow().Integer(0).Real(0.1).Real(0.1).Text("approach").Optional(std::nullopt);
  log.AppendRow().Integer(1).Real(-1.0 / 3.0).Real(2.0).Text("retract").Optional(2.5e-3);
  const auto force = log.Numbers("force_N");
  ASSERT_TRUE(force);
  ASSERT_EQ(force->size(), 2u);
  EXPECT_EQ((*force)[1], -1.0 / 3.0);  // bit for bit
  const auto deficit = log.Numbers("deficit_time_s");
  ASSERT_TRUE(deficit);
  EXPECT_TRUE(std::isnan((*deficit)[0]));
  EXPECT_FALSE(log.Present(4, 0));
  EXPECT_TRUE(log.Present(4, 1));
  EXPECT_FALSE(log.Numbers("segment"));
  EXPECT_FALSE(log.Numbers("no_such_column"));
  EXPECT_EQ(log.Text(*log.Find("segment"), 0), "approach");
  EXPECT_EQ(log.Text(*log.Find("segment"), 1), "retract");
}

// keep_rows = false: the file has every row, the memory at most one block (the last rows are forgotten after
// Finish), and the row count stays.
TEST_F(RunLogTest, AWriterThatKeepsNoRowsStillWritesThemAll) {
  RunLog log(kColumns);
  LogWriter writer(log, (root_ / "log.csv").string(), 10, /*keep_rows=*/false, 1000);
  for (int i = 0; i < 25; ++i) {
    log.AppendRow().Integer(i).Real(i * 0.5).Real(i).Text(i < 12 ? "approach" : "retract").Optional(std::nullopt);
    writer.RowAppended();
    EXPECT_LT(log.rows() - log.first_stored_row(), 10u);
  }
  writer.Finish();
  EXPECT_EQ(log.rows(), 25u);
  EXPECT_EQ(log.first_stored_row(), 25u);
  const std::vector<std::string> lines = Lines(ReadFile(root_ / "log.csv"));
  ASSERT_EQ(lines.size(), 26u);
  EXPECT_EQ(lines[0], log.Header());
  EXPECT_EQ(lines[13], "12,6,12,retract,");
}

// The RunLog a run returns formats to its log.csv line for line (force curve: reals and a text column;
// teleoperation: integers, flags and the exact operator drive force), and the in-memory run has the same log.
TEST_F(RunLogTest, TheRunsMemoryIsItsFile) {
  for (const config::Scenario& scenario : {ShortForceCurve(), ShortTouch()}) {
    RunOptions options;
    options.out_dir = (root_ / scenario.GetChoice("experiment.kind")).string();
    const RunResult run = RunExperiment(scenario, options);
    ASSERT_TRUE(run.ok) << run.message;
    const std::vector<std::string> lines = Lines(ReadFile(fs::path(options.out_dir) / "log.csv"));
    ASSERT_EQ(lines.size(), run.log.rows() + 1);
    ASSERT_EQ(run.log.first_stored_row(), 0u);
    EXPECT_EQ(lines[0], run.log.Header());
    for (std::size_t row = 0; row < run.log.rows(); ++row) {
      ASSERT_EQ(lines[row + 1] + "\n", LineOf(run.log, row)) << "row " << row;
    }
    EXPECT_EQ(ReadFile(fs::path(options.out_dir) / "summary.json"), run.summary_json);

    const RunResult memory = RunExperimentInMemory(scenario, {});
    ASSERT_EQ(memory.log.rows(), run.log.rows());
    for (std::size_t row = 0; row < memory.log.rows(); ++row) {
      ASSERT_EQ(LineOf(memory.log, row), LineOf(run.log, row)) << "row " << row;
    }
  }
}

// While the experiment runs, log.csv on disk is the header and whole blocks of block_rows complete lines: what a
// killed run leaves. Checked from the progress callback at every 500th call.
TEST_F(RunLogTest, TheFileOfARunningExperimentEndsWithACompleteLine) {
  RunOptions options;
  options.out_dir = (root_ / "a").string();
  long calls = 0;
  long checked = 0;
  const fs::path path = fs::path(options.out_dir) / "log.csv";
  options.progress = [&](double) {
    if (++calls % 500 != 0) return;
    const std::string on_disk = ReadFile(path);
    ASSERT_FALSE(on_disk.empty());
    EXPECT_EQ(on_disk.back(), '\n');
    const std::vector<std::string> lines = Lines(on_disk);
    EXPECT_EQ((lines.size() - 1) % 100, 0u);  // logging.block_rows = 100
    for (std::size_t i = 1; i < lines.size(); ++i) {
      EXPECT_EQ(std::count(lines[i].begin(), lines[i].end(), ','), 7) << "line " << i;
    }
    ++checked;
  };
  ASSERT_TRUE(RunExperiment(ShortForceCurve(), options).ok);
  EXPECT_GT(checked, 3);
}

// An in-memory run writes nothing: not in the working directory, not in the temporary directory.
TEST_F(RunLogTest, AnInMemoryRunCreatesNoFiles) {
  const fs::path cwd = root_ / "cwd";
  const fs::path tmp = root_ / "tmp";
  fs::create_directories(cwd);
  fs::create_directories(tmp);
  const fs::path previous = fs::current_path();
  const char* previous_tmpdir = ::getenv("TMPDIR");
  const std::string saved_tmpdir = previous_tmpdir ? previous_tmpdir : "";
  fs::current_path(cwd);
  ::setenv("TMPDIR", tmp.c_str(), 1);
  RunOptions options;
  options.out_dir = "not_created";  // ignored
  const RunResult run = RunExperimentInMemory(ShortForceCurve(), options);
  fs::current_path(previous);
  if (previous_tmpdir) {
    ::setenv("TMPDIR", saved_tmpdir.c_str(), 1);
  } else {
    ::unsetenv("TMPDIR");
  }
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_GT(run.log.rows(), 1000u);
  EXPECT_THAT(run.summary_json, ::testing::HasSubstr("\"log_rows\": " + std::to_string(run.log.rows())));
  EXPECT_TRUE(fs::is_empty(cwd));
  EXPECT_TRUE(fs::is_empty(tmp));
}

}  // namespace
}  // namespace nanoteleop::runner
