// The link keys in a closed-loop run (runner/session_loop.h, docs/run.md): the logged link columns, their agreement
// with the session's summary, and the determinism of a seeded lossy link.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/scenario_schema.h"
#include "runner/runner.h"

namespace nanoteleop::runner {
namespace {

const std::vector<std::string> kLossyLink = {
    "link.delay=5 ms",           "link.jitter=2 ms",         "link.loss_probability=0.2",
    "link.loss_burst_length=3",  "link.reorder_probability=0.05", "link.duplicate_probability=0.05",
    "link.outages=0.5 s 0.1 s",  "link.feedback.delay=8 ms",
};

RunResult RunOfKind(const std::string& kind, std::vector<std::string> sets) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=" + kind);
  scenario.ApplySet("run.duration=1 s");
  for (const std::string& set : sets) scenario.ApplySet(set);
  return RunExperimentInMemory(scenario, RunOptions{});
}

std::vector<std::string> With(std::vector<std::string> sets, const std::string& more) {
  sets.push_back(more);
  return sets;
}

// Every field of both logs as log.csv writes it.
std::string Text(const RunLog& log) {
  std::string out = log.Header() + "\n";
  for (std::size_t row = log.first_stored_row(); row < log.rows(); ++row) log.AppendLine(out, row);
  return out;
}

double Last(const RunLog& log, const std::string& column) { return log.Numbers(column)->back(); }

TEST(SessionLinkLog, PerfectLinkDeliversEveryMessageOnItsTick) {
  const RunResult run = RunOfKind("teleoperation", {});
  ASSERT_TRUE(run.ok) << run.message;
  const RunLog& log = run.log;
  const auto sent = *log.Numbers("link_command_sent");
  const auto delivered = *log.Numbers("link_feedback_delivered");
  const auto command_age = *log.Numbers("link_command_age_s");
  const auto feedback_age = *log.Numbers("link_feedback_age_s");
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(sent[i], static_cast<double>(i + 1));
    EXPECT_EQ(delivered[i], static_cast<double>(i + 1));
    EXPECT_NEAR(command_age[i], 1e-3, 1e-12);  // stamped at the tick's start, 1 ms before its end
    EXPECT_NEAR(feedback_age[i], 0.0, 1e-12);  // stamped at the slave tick's end
  }
  EXPECT_EQ(Last(log, "link_command_lost"), 0.0);
  EXPECT_EQ(Last(log, "link_feedback_lost"), 0.0);
}

TEST(SessionLinkLog, LoggedCountsEqualTheSummaryOfALossyRun) {
  for (const std::string kind : {"teleoperation", "particle_pushing"}) {
    SCOPED_TRACE(kind);
    const RunResult run = RunOfKind(kind, kLossyLink);
    ASSERT_TRUE(run.ok) << run.message;
    const nlohmann::json link = nlohmann::json::parse(run.summary_json)["link"];
    for (const std::string direction : {"command", "feedback"}) {
      SCOPED_TRACE(direction);
      const nlohmann::json& stats = link[direction];
      EXPECT_GT(stats["lost"].get<double>(), 0.0);
      EXPECT_GT(stats["lost_in_outage"].get<double>(), 0.0);
      EXPECT_EQ(Last(run.log, "link_" + direction + "_lost"), stats["lost"].get<double>());
      EXPECT_EQ(Last(run.log, "link_" + direction + "_sent"), stats["sent"].get<double>());
      EXPECT_EQ(Last(run.log, "link_" + direction + "_delivered"), stats["delivered"].get<double>());
      EXPECT_EQ(stats["sent"].get<double>(), static_cast<double>(run.log.rows()));
    }
  }
}

TEST(SessionLinkLog, SessionLogsEndWithTheNetworkEnergyAndTheSummaryHasItsMinimum) {
  for (const std::string kind : {"teleoperation", "particle_pushing"}) {
    SCOPED_TRACE(kind);
    const RunResult run = RunOfKind(kind, With(kLossyLink, "passivity.method=one_port"));
    ASSERT_TRUE(run.ok) << run.message;
    const std::vector<LogColumn>& columns = run.log.columns();
    ASSERT_GE(columns.size(), 3u);
    EXPECT_EQ(std::string(columns[columns.size() - 3].name), "energy_network_x_J");
    EXPECT_EQ(std::string(columns[columns.size() - 1].name), "energy_network_z_J");
    double min_logged = 0.0;
    for (const std::string axis : {"x", "y", "z"}) {
      const auto energy = *run.log.Numbers("energy_network_" + axis + "_J");
      for (const double e : energy) min_logged = std::min(min_logged, e);
    }
    const nlohmann::json summary = nlohmann::json::parse(run.summary_json);
    EXPECT_EQ(summary["passivity_method"], "one_port");
    // Every tick is logged (logging.every = 1); the log prints 12 significant digits.
    EXPECT_NEAR(summary["min_energy_network_J"].get<double>(), min_logged, 1e-11 * std::abs(min_logged) + 1e-15);
    EXPECT_GE(summary["dissipated_energy_J"].get<double>(), 0.0);
  }
}

TEST(SessionLinkLog, TheAgeOfTheNewestFeedbackIsItsDelay) {
  // Without reordering or loss, the newest feedback the master holds is 8 ms ± 2 ms old, plus up to a tick of
  // waiting for the next message to arrive; before the first has arrived the field is empty.
  const RunResult run = RunOfKind("teleoperation", {"link.delay=8 ms", "link.jitter=2 ms"});
  ASSERT_TRUE(run.ok) << run.message;
  const auto age = *run.log.Numbers("link_feedback_age_s");
  EXPECT_TRUE(std::isnan(age.front()));
  double min_age = 1.0;
  double max_age = 0.0;
  for (const double a : age) {
    if (std::isnan(a)) continue;
    min_age = std::min(min_age, a);
    max_age = std::max(max_age, a);
  }
  EXPECT_GE(min_age, 0.006 - 1e-9);
  EXPECT_LE(max_age, 0.011 + 1e-9);
}

TEST(SessionLinkLog, ASeededLossyRunRepeatsBitForBitAndAnotherSeedDiffers) {
  const std::vector<std::string> seeded = With(kLossyLink, "link.seed=7");
  const std::string first = Text(RunOfKind("teleoperation", seeded).log);
  EXPECT_EQ(Text(RunOfKind("teleoperation", seeded).log), first);
  EXPECT_NE(Text(RunOfKind("teleoperation", With(kLossyLink, "link.seed=8")).log), first);
  // link.seed = run.seed is the auto link: the schedule is the run seed's substreams either way.
  EXPECT_EQ(Text(RunOfKind("teleoperation", With(kLossyLink, "run.seed=7")).log),
            Text(RunOfKind("teleoperation", With(With(kLossyLink, "run.seed=7"), "link.seed=auto")).log));
  EXPECT_EQ(Text(RunOfKind("teleoperation", With(seeded, "run.seed=7")).log),
            Text(RunOfKind("teleoperation", With(kLossyLink, "run.seed=7")).log));
}

}  // namespace
}  // namespace nanoteleop::runner
