#include "live/live_session.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "common/csv_table.h"
#include "common/error.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"
#include "teleop/master_safety.h"

namespace nanoteleop::live {
namespace {

namespace fs = std::filesystem;

config::Scenario Touch() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=teleoperation");
  return scenario;
}

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("nanoteleop_live_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::size_t CountLines(const fs::path& path) {
  std::ifstream in(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

// Polls the newest frame until `done` (at most 5 s).
LiveFrame WaitForFrame(const LiveSession& session, const std::function<bool(const LiveFrame&)>& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  LiveFrame frame = session.frames().Load();
  while (!done(frame) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    frame = session.frames().Load();
  }
  return frame;
}

// The master's gate engaged after the safe start: force is rendered.
bool Engaged(const LiveFrame& f) {
  return f.sample.safety_master_mode == static_cast<std::int32_t>(teleop::MasterSafetyMode::kEngaged) &&
         f.sample.sequence > 0;
}

TEST(LiveSessionTest, APacedRunPublishesEveryTickAndLeavesAReplayableLog) {
  const std::string dir = TempDir("paced");
  LiveSessionOptions options;
  options.out_dir = dir;
  options.duration_s = 0.3;
  LiveSession session(Touch(), std::move(options));
  ASSERT_FALSE(session.notes().empty());  // safety.enabled switched on, said once
  EXPECT_NE(session.notes()[0].find("safety.enabled = true"), std::string::npos);
  LiveCommand down;
  down.kind = LiveCommandKind::kMove;
  down.delta = {0.0, 0.0, -1e-3};
  ASSERT_TRUE(session.commands().Push(down));
  const auto start = std::chrono::steady_clock::now();
  session.Start();
  std::uint64_t version = 0;
  std::uint64_t seen = 0;
  while (!session.finished()) {
    session.frames().Load(&version);
    seen = std::max(seen, version);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const LiveSessionResult result = session.Wait();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(result.ok) << result.message;
  // 300 ticks at 1 kHz on the wall clock: not faster than real time (absolute pacing), and the frames kept coming.
  EXPECT_EQ(result.timing.ticks, 300u);
  EXPECT_GE(wall_s, 0.299);
  EXPECT_EQ(result.timing.period_s, 1e-3);
  EXPECT_GT(seen, 250u);  // one frame per tick; the reader polls every ms
  EXPECT_LE(result.timing.overruns, result.timing.ticks);
  EXPECT_GE(result.timing.max_lateness_s, 0.0);
  const LiveFrame last = session.frames().Load();
  EXPECT_TRUE(last.finished);
  EXPECT_EQ(last.sample.sequence, 299u);
  EXPECT_EQ(last.timing.ticks, 300u);
  EXPECT_TRUE(last.simulated_device);
  EXPECT_LT(last.p_intent_M[2], session.params().intention.Sample(0.0).position.z());  // the move went down

  // The run directory: a complete log, the operator input, the events and a scenario that replays it.
  EXPECT_EQ(CountLines(fs::path(dir) / "log.csv"), 301u);
  EXPECT_EQ(CountLines(fs::path(dir) / "operator_input.csv"), 302u);  // a comment, the header, 300 rows
  std::ifstream events(fs::path(dir) / "events.csv");
  std::string text((std::istreambuf_iterator<char>(events)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(",0,move,0,0,-0.001"), std::string::npos) << text;
  EXPECT_NE(text.find(",0,gate_stop,"), std::string::npos) << text;  // the safe start
  EXPECT_NE(text.find("gate_re_enable"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "summary.json"));
  EXPECT_NE(result.summary_json.find("\"live\""), std::string::npos);
  EXPECT_NE(result.summary_json.find("\"deadline_misses\""), std::string::npos);
  const runner::ReplayReport replay = runner::ReplayExperiment(dir);
  EXPECT_TRUE(replay.match) << replay.message;
  EXPECT_EQ(replay.rows_compared, 300);
  fs::remove_all(dir);
}

TEST(LiveSessionTest, TheEmergencyStopZeroesTheForceAtOnceAndOnlyTheClearBringsItBack) {
  const std::string dir = TempDir("estop");
  LiveSessionOptions options;
  options.out_dir = dir;
  LiveSession session(Touch(), std::move(options));
  session.Start();
  // The safe start: no force until the gate has rejoined (safety.rejoin_quiet_time, 0.2 s).
  ASSERT_TRUE(Engaged(WaitForFrame(session, Engaged)));
  const LiveFrame before = session.frames().Load();
  EXPECT_GE(before.sample.time_s, 0.2);
  ASSERT_NE(before.sample.f_H_M[2], 0.0);  // the attraction, felt
  LiveCommand stop;
  stop.kind = LiveCommandKind::kEmergencyStop;
  ASSERT_TRUE(session.commands().Push(stop));
  const LiveFrame stopped = WaitForFrame(session, [](const LiveFrame& f) { return f.emergency_stop; });
  ASSERT_TRUE(stopped.emergency_stop);
  EXPECT_EQ(stopped.sample.f_H_M[2], 0.0);  // from the tick of the press on
  EXPECT_EQ(stopped.sample.safety_master_mode, static_cast<std::int32_t>(teleop::MasterSafetyMode::kSafeStop));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const LiveFrame latched = session.frames().Load();
  EXPECT_TRUE(latched.emergency_stop);  // latched: time alone does not clear it
  EXPECT_EQ(latched.sample.f_H_M[2], 0.0);
  LiveCommand clear;
  clear.kind = LiveCommandKind::kClearEmergencyStop;
  ASSERT_TRUE(session.commands().Push(clear));
  const LiveFrame again = WaitForFrame(session, [&](const LiveFrame& f) {
    return !f.emergency_stop && Engaged(f) && f.sample.sequence > latched.sample.sequence;
  });
  EXPECT_FALSE(again.emergency_stop);
  EXPECT_NE(again.sample.f_H_M[2], 0.0);
  LiveCommand quit;
  quit.kind = LiveCommandKind::kQuit;
  ASSERT_TRUE(session.commands().Push(quit));
  const LiveSessionResult result = session.Wait();
  ASSERT_TRUE(result.ok);
  EXPECT_NE(result.summary_json.find("\"emergency_stops\": 1"), std::string::npos) << result.summary_json;
  // The replay presses the same stop and re-enables at the same ticks.
  const runner::ReplayReport replay = runner::ReplayExperiment(dir);
  EXPECT_TRUE(replay.match) << replay.message;
  fs::remove_all(dir);
}

TEST(LiveSessionTest, TheClutchKeyHoldsTheTipWhileOpenAndClosingContinuesWithoutAJump) {
  const std::string dir = TempDir("clutch");
  LiveSessionOptions options;
  options.out_dir = dir;
  LiveSession session(Touch(), std::move(options));
  const double alpha_p = session.params().scaling.scale_factors.slave_meters_per_master_meter.z();
  session.Start();
  ASSERT_TRUE(Engaged(WaitForFrame(session, Engaged)));
  LiveCommand clutch;
  clutch.kind = LiveCommandKind::kClutchToggle;
  LiveCommand up;
  up.kind = LiveCommandKind::kMove;
  up.delta = {0.0, 0.0, 3e-3};
  LiveCommand down = up;
  down.delta = {0.0, 0.0, -2e-3};
  ASSERT_TRUE(session.commands().Push(clutch));
  ASSERT_TRUE(session.commands().Push(up));
  const LiveFrame open = WaitForFrame(session, [](const LiveFrame& f) { return f.clutch_open; });
  ASSERT_TRUE(open.clutch_open);
  EXPECT_FALSE(open.sample.clutch_engaged);
  EXPECT_EQ(open.sample.f_H_M[2], 0.0);  // no force feedback while open
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(session.commands().Push(clutch));
  ASSERT_TRUE(session.commands().Push(down));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const LiveFrame closed = session.frames().Load();
  EXPECT_FALSE(closed.clutch_open);
  EXPECT_TRUE(closed.sample.clutch_engaged);
  LiveCommand quit;
  quit.kind = LiveCommandKind::kQuit;
  ASSERT_TRUE(session.commands().Push(quit));
  const LiveSessionResult result = session.Wait();
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_NE(result.summary_json.find("\"clutch_toggles\": 2"), std::string::npos) << result.summary_json;

  // Every tick from the log: the first opening after the safe start, the closing after it, the last row.
  const common::CsvTable log = common::ReadCsvTable((fs::path(dir) / "log.csv").string());
  const std::vector<double>& engaged_col = log.numeric[*log.Find("clutch_engaged")];
  const std::vector<double>& hand = log.numeric[*log.Find("master_position_m")];
  const std::vector<double>& tip = log.numeric[*log.Find("slave_reference_m")];
  std::size_t first_engaged = 0;
  while (first_engaged < log.rows() && engaged_col[first_engaged] == 0.0) ++first_engaged;
  std::size_t opened = first_engaged;
  while (opened < log.rows() && engaged_col[opened] == 1.0) ++opened;
  std::size_t closed_at = opened;
  while (closed_at < log.rows() && engaged_col[closed_at] == 0.0) ++closed_at;
  ASSERT_LT(closed_at, log.rows());
  const std::size_t last = log.rows() - 1;
  // Open: the hand went up by nearly 3 mm (3 nm at the tip at alpha_p), the tip's reference did not move.
  EXPECT_GT(hand[closed_at - 1] - hand[opened - 1], 2.5e-3);
  for (std::size_t i = opened; i < closed_at; ++i) ASSERT_EQ(tip[i], tip[opened - 1]) << "row " << i;
  // Closed: no jump (without re-anchoring the tip would jump by alpha_p * 3 mm = 3 nm) ...
  EXPECT_LT(std::abs(tip[closed_at] - tip[closed_at - 1]), 1e-12);
  // ... and the tip follows the hand's 2 mm down from where it stopped: alpha_p * (hand travel since the close).
  const double hand_travel = hand[last] - hand[closed_at - 1];
  EXPECT_LT(hand_travel, -1.5e-3);
  EXPECT_NEAR(tip[last] - tip[closed_at - 1], alpha_p * hand_travel, 0.02 * alpha_p * std::abs(hand_travel));

  std::ifstream events(fs::path(dir) / "events.csv");
  const std::string text((std::istreambuf_iterator<char>(events)), std::istreambuf_iterator<char>());
  std::size_t toggles = 0;
  for (std::size_t at = text.find(",clutch_toggle,"); at != std::string::npos;
       at = text.find(",clutch_toggle,", at + 1)) {
    ++toggles;
  }
  EXPECT_EQ(toggles, 2u) << text;
  std::ifstream resolved(fs::path(dir) / "scenario.resolved.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(resolved)), std::istreambuf_iterator<char>());
  EXPECT_NE(yaml.find("clutch_toggle_at"), std::string::npos);
  // The replay opens and closes the clutch at the same ticks, from scaling.clutch_toggle_at.
  const runner::ReplayReport replay = runner::ReplayExperiment(dir);
  EXPECT_TRUE(replay.match) << replay.message;
  EXPECT_EQ(replay.rows_compared, static_cast<long>(log.rows()));
  fs::remove_all(dir);
}

TEST(LiveSessionTest, TheSimDeadManKeyStopsTheForce) {
  LiveSession session(Touch(), LiveSessionOptions{});
  session.Start();
  ASSERT_TRUE(Engaged(WaitForFrame(session, Engaged)));
  LiveCommand toggle;
  toggle.kind = LiveCommandKind::kDeadManToggle;
  ASSERT_TRUE(session.commands().Push(toggle));
  const LiveFrame released = WaitForFrame(session, [](const LiveFrame& f) { return f.dead_man_released; });
  ASSERT_TRUE(released.dead_man_released);
  EXPECT_EQ(released.sample.f_H_M[2], 0.0);
  ASSERT_TRUE(session.commands().Push(toggle));
  const LiveFrame back = WaitForFrame(session, [&](const LiveFrame& f) {
    return !f.dead_man_released && Engaged(f) && f.sample.sequence > released.sample.sequence;
  });
  EXPECT_NE(back.sample.f_H_M[2], 0.0);
  session.RequestStop();
  EXPECT_TRUE(session.Wait().ok);
}

TEST(LiveSessionTest, RefusesAScenarioThatIsNotALiveTouch) {
  config::Scenario curve(config::ScenarioSchema());
  EXPECT_THROW(LiveSession(curve, LiveSessionOptions{}), config::ScenarioError);
  config::Scenario scripted = Touch();
  scripted.ApplySet("safety.enabled=true");
  scripted.ApplySet("safety.re_enable_at=1 s");
  try {
    LiveSession session(scripted, LiveSessionOptions{});
    FAIL() << "accepted";
  } catch (const config::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set: safety.re_enable_at: 1 s: must be none for a live session: the operator presses the keys");
  }
}

}  // namespace
}  // namespace nanoteleop::live
