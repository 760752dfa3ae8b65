#pragma once
// A fresh run directory per test case (under the gtest temporary directory, named by suite, case and process, so
// ctest's parallel processes never share one) and a helper that runs a scenario into it and reads its
// summary.json: the fixture of the runner/ experiment-kind tests; and a short force curve they share.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "config/scenario.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"

namespace nanoteleop::runner::test_support {

class RunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::path(::testing::TempDir()) /
            (std::string(info->test_suite_name()) + "_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  /// Runs `scenario` into root_/name (expects success, not interrupted) and returns its summary.json.
  nlohmann::json Run(const config::Scenario& scenario, const std::string& name) {
    RunOptions options;
    options.out_dir = (root_ / name).string();
    const RunResult result = RunExperiment(scenario, options);
    EXPECT_TRUE(result.ok) << result.message;
    EXPECT_FALSE(result.interrupted);
    std::ifstream in(std::filesystem::path(options.out_dir) / "summary.json");
    return nlohmann::json::parse(in);
  }

  std::filesystem::path root_;
};

/// A short force curve (~3600 quasi-static ticks) with the capillary neck, so it has jump-in and pull-off (at the
/// kink d = a0, F_po ≈ 25 nN), logged in blocks of 100 rows.
inline config::Scenario ShortForceCurve() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.name=short");
  scenario.ApplySet("force_curve.start=30 nm");
  scenario.ApplySet("force_curve.end=-5 nm");
  scenario.ApplySet("force_curve.retract_end=140 nm");  // past the pull-off (≈ F_po/k_c ≈ 125 nm)
  scenario.ApplySet("logging.block_rows=100");
  return scenario;
}

/// A numeric summary entry (NaN, and a failed expectation, when absent or not a number).
inline double Value(const nlohmann::json& summary, const char* key) {
  EXPECT_TRUE(summary.contains(key) && summary[key].is_number()) << key;
  return summary.value(key, std::nan(""));
}

}  // namespace nanoteleop::runner::test_support
