#pragma once
// A fresh run directory per test case (under the gtest temporary directory, named by suite, case and process, so
// ctest's parallel processes never share one) and a helper that runs a scenario into it and reads its
// summary.json: the fixture of the runner/ experiment-kind tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "config/scenario.h"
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

/// A numeric summary entry (NaN, and a failed expectation, when absent or not a number).
inline double Value(const nlohmann::json& summary, const char* key) {
  EXPECT_TRUE(summary.contains(key) && summary[key].is_number()) << key;
  return summary.value(key, std::nan(""));
}

}  // namespace nanoteleop::runner::test_support
