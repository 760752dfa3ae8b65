#pragma once
// Noiseless fit data without any text rounding: a run of the scenario in memory (runner::RunExperimentInMemory),
// written as a CSV with the log's header and every number with 17 significant digits (%.17g round-trips the
// double), text columns as logged. At the true keys every simulated value then equals its datum bit for bit.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "config/scenario.h"
#include "runner/run_log.h"
#include "runner/runner.h"

namespace nanoteleop::calibration::test_support {

/// Runs `scenario` in memory and writes its log exactly to `path`; returns `path`.
inline std::string WriteExactLog(const config::Scenario& scenario, const std::string& path) {
  const runner::RunResult run = runner::RunExperimentInMemory(scenario, {});
  EXPECT_TRUE(run.ok) << run.message;
  const runner::RunLog& log = run.log;
  std::ofstream out(path, std::ios::binary);
  out << log.Header() << "\n";
  std::string line;
  char number[32];
  for (std::size_t row = 0; row < log.rows(); ++row) {
    line.clear();
    for (std::size_t c = 0; c < log.columns().size(); ++c) {
      if (c > 0) line += ',';
      const runner::LogColumn& column = log.columns()[c];
      if (column.kind == runner::LogColumnKind::kText || !log.Present(c, row)) {
        log.AppendField(line, c, row);
      } else {
        std::snprintf(number, sizeof number, "%.17g", (*log.Numbers(column.name))[row]);
        line += number;
      }
    }
    out << line << "\n";
  }
  EXPECT_TRUE(out.good()) << path;
  return path;
}

}  // namespace nanoteleop::calibration::test_support
