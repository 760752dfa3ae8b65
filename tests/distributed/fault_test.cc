// kill -9 of either process of a real-time session over DDS loopback, in repeated trials: the survivor must reach
// its safe state within the bounds of docs/safety.md (issue 14 item 4) — the master's force zero within 2 ms of its
// watchdog's declaration, declared N periods after the last frame; the slave holding and retracted by
// safety.retract_distance — and a restarted slave must rejoin only through the operator's re-enable. The programs
// are the real `nanoteleop master` and `nanoteleop slave`; kill times come from a seeded generator.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/random.h"

extern char** environ;

namespace nanoteleop::distributed {
namespace {

namespace fs = std::filesystem;

constexpr int kTrials = 20;           // each way (issue 14: >= 20)
// safety.watchdog_periods: 40 ms at 1 kHz, not the default 10 ms: the suite runs two tests at once on two cores,
// and a 10 ms gap between two real-time frames then happens (measured: master ticks up to 12 ms late), which trips
// a watchdog before the kill; the bounds checked below are relative to the declaration, whatever N is.
constexpr int kWatchdogPeriods = 40;
constexpr double kRetract_m = 200e-9;  // safety.retract_distance

class Process {
 public:
  explicit Process(std::vector<std::string> args) {
    args.insert(args.begin(), NANOTELEOP_CLI);
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    EXPECT_EQ(posix_spawn(&pid_, NANOTELEOP_CLI, &files, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&files);
  }
  ~Process() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      Wait();
    }
  }
  void Signal(int signal) const { ::kill(pid_, signal); }
  /// Exit code, or 128 + signal.
  int Wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
};

struct Csv {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;
  const std::string& At(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
  double Number(std::size_t row, const std::string& name) const { return std::stod(At(row, name)); }
};

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  const auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream stream(text);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    if (!text.empty() && text.back() == ',') fields.emplace_back();
    return fields;
  };
  if (std::getline(in, line)) {
    const std::vector<std::string> names = split(line);
    for (std::size_t i = 0; i < names.size(); ++i) csv.column[names[i]] = i;
  }
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

// The session of every trial: the reference touch, real time, its own domain and partition.
std::vector<std::string> SessionArgs(const std::string& command, int trial, const std::string& duration) {
  const int domain = 1 + (::getpid() * 13 + trial) % 229;
  return {command,
          std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/teleoperated_touch.yaml",
          "--clock=realtime",
          "--quiet",
          "--set", "dds.domain_id=" + std::to_string(domain),
          "--set", "dds.partition=fault-" + std::to_string(::getpid()) + "-" + std::to_string(trial),
          "--set", "run.duration=" + duration,
          "--set", "safety.enabled=true",
          "--set", "safety.watchdog_periods=" + std::to_string(kWatchdogPeriods)};
}

fs::path TrialDirectory(const std::string& name, int trial) {
  const fs::path dir = fs::temp_directory_path() / ("nanoteleop-fault-" + std::to_string(::getpid())) /
                       (name + "-" + std::to_string(trial));
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

bool LinkDown(const std::string& state) { return state == "lost" || state == "peer_restarted"; }

TEST(DistributedFaultTest, KillingTheSlaveZeroesTheMastersForceWithinTwoMillisecondsOfTheDeclaration) {
  common::RandomGenerator random(20261225);
  int safe = 0;
  double worst_zero_delay_ms = 0.0;
  int worst_declaration_ticks = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const fs::path out = TrialDirectory("slave-killed", trial);
    Process slave(SessionArgs("slave", trial, "1 s"));
    std::vector<std::string> master_args = SessionArgs("master", trial, "1 s");
    master_args.insert(master_args.end(), {"--out", out.string(), "--no-plot"});
    Process master(master_args);
    std::this_thread::sleep_for(std::chrono::duration<double>(0.35 + 0.3 * random.Uniform()));
    slave.Signal(SIGKILL);
    ASSERT_EQ(master.Wait(), 0) << "trial " << trial << ": the master must finish its run in its safe state";
    const Csv log = ReadCsv(out / "log.csv");
    ASSERT_GT(log.rows.size(), 900u) << "trial " << trial;
    // L: the last tick at which a feedback arrived; D: the tick the watchdog declared the link down.
    std::size_t last_feedback = 0;
    for (std::size_t r = 1; r < log.rows.size(); ++r) {
      if (log.At(r, "link_feedback_delivered") != log.At(r - 1, "link_feedback_delivered")) last_feedback = r;
    }
    std::size_t declared = log.rows.size();
    for (std::size_t r = last_feedback; r < log.rows.size(); ++r) {
      if (LinkDown(log.At(r, "safety_feedback_link"))) {
        declared = r;
        break;
      }
    }
    ASSERT_LT(declared, log.rows.size()) << "trial " << trial << ": the loss was never declared";
    const int ticks = static_cast<int>(declared - last_feedback);
    // Declared on the N-th missed period after the last arrival (the watchdog counts master ticks).
    EXPECT_GE(ticks, kWatchdogPeriods) << "trial " << trial;
    EXPECT_LE(ticks, kWatchdogPeriods + 1) << "trial " << trial;
    worst_declaration_ticks = std::max(worst_declaration_ticks, ticks);
    // The force on every axis is exactly zero from the declaration on; the first zero tick's delay after it.
    std::size_t first_zero = log.rows.size();
    bool stays_zero = true;
    for (std::size_t r = declared; r < log.rows.size(); ++r) {
      const bool zero = log.Number(r, "master_force_N") == 0.0 && log.Number(r, "master_force_x_N") == 0.0 &&
                        log.Number(r, "master_force_y_N") == 0.0;
      if (zero && first_zero == log.rows.size()) first_zero = r;
      if (first_zero != log.rows.size() && !zero) stays_zero = false;
    }
    const double zero_delay_ms = log.Number(first_zero, "time_s") * 1e3 - log.Number(declared, "time_s") * 1e3;
    worst_zero_delay_ms = std::max(worst_zero_delay_ms, zero_delay_ms);
    EXPECT_LE(zero_delay_ms, 2.0 + 1e-9) << "trial " << trial;
    EXPECT_TRUE(stays_zero) << "trial " << trial;
    if (ticks >= kWatchdogPeriods && ticks <= kWatchdogPeriods + 1 && zero_delay_ms <= 2.0 + 1e-9 && stays_zero) {
      ++safe;
    }
  }
  std::printf("slave killed: %d/%d trials safe; declared %d ticks (at most) after the last feedback; master force "
              "zero at most %.3f ms after the declaration\n",
              safe, kTrials, worst_declaration_ticks, worst_zero_delay_ms);
  EXPECT_EQ(safe, kTrials);
}

TEST(DistributedFaultTest, KillingTheMasterPutsTheSlaveIntoItsRetractedSafeHold) {
  common::RandomGenerator random(20261226);
  int safe = 0;
  double worst_retract_error_m = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const fs::path dir = TrialDirectory("master-killed", trial);
    fs::create_directories(dir);
    std::vector<std::string> slave_args = SessionArgs("slave", 100 + trial, "5 s");
    slave_args.insert(slave_args.end(), {"--log", (dir / "slave.csv").string()});
    Process slave(slave_args);
    std::vector<std::string> master_args = SessionArgs("master", 100 + trial, "5 s");
    master_args.insert(master_args.end(), {"--out", (dir / "run").string(), "--no-plot"});
    Process master(master_args);
    std::this_thread::sleep_for(std::chrono::duration<double>(0.35 + 0.3 * random.Uniform()));
    master.Signal(SIGKILL);
    master.Wait();
    // The declaration takes N periods, the retraction ramp retract_distance / retract_speed = 0.2 s after it.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    slave.Signal(SIGINT);
    EXPECT_EQ(slave.Wait(), 130) << "trial " << trial << ": a stopped slave exits 130";
    const Csv log = ReadCsv(dir / "slave.csv");
    ASSERT_GT(log.rows.size(), 300u) << "trial " << trial;
    std::size_t last_command = 0;
    for (std::size_t r = 0; r < log.rows.size(); ++r) {
      if (log.At(r, "command_fresh") == "1") last_command = r;
    }
    std::size_t declared = log.rows.size();
    for (std::size_t r = last_command; r < log.rows.size(); ++r) {
      if (LinkDown(log.At(r, "command_link"))) {
        declared = r;
        break;
      }
    }
    ASSERT_LT(declared, log.rows.size()) << "trial " << trial << ": the loss was never declared";
    const int ticks = static_cast<int>(declared - last_command);
    EXPECT_GE(ticks, kWatchdogPeriods) << "trial " << trial;
    EXPECT_LE(ticks, kWatchdogPeriods + 1) << "trial " << trial;
    bool holds = true;
    for (std::size_t r = declared; r < log.rows.size(); ++r) holds = holds && log.At(r, "safe_hold") == "1";
    EXPECT_TRUE(holds) << "trial " << trial << ": the slave must hold from the declaration on";
    // The reference rose by exactly the retraction distance above where the stage was when the hold began — at
    // the declaration, or earlier when the master had already stopped it (a gap of N periods under load trips
    // the master's own watchdog, and its kMasterSafeStop commands put the slave into the hold).
    std::size_t hold_start = declared;
    while (hold_start > 0 && log.At(hold_start - 1, "safe_hold") == "1") --hold_start;
    const double rise = log.Number(log.rows.size() - 1, "slave_reference_z_m") -
                        log.Number(hold_start == 0 ? 0 : hold_start - 1, "slave_position_z_m");
    const double error = std::abs(rise - kRetract_m);
    worst_retract_error_m = std::max(worst_retract_error_m, error);
    EXPECT_LT(error, 2e-9) << "trial " << trial << ": retracted " << rise << " m";
    if (ticks >= kWatchdogPeriods && ticks <= kWatchdogPeriods + 1 && holds && error < 2e-9) ++safe;
  }
  std::printf("master killed: %d/%d trials safe (slave holding, retracted by 200 nm within %.3g m)\n", safe, kTrials,
              worst_retract_error_m);
  EXPECT_EQ(safe, kTrials);
}

TEST(DistributedFaultTest, ARestartedSlaveRejoinsOnlyThroughTheOperatorsReEnable) {
  const fs::path out = TrialDirectory("slave-restarted", 0);
  std::vector<std::string> session = SessionArgs("slave", 500, "3 s");
  session.insert(session.end(), {"--set", "safety.re_enable_at=2 s"});
  std::vector<std::string> master_args = session;
  master_args[0] = "master";
  master_args.insert(master_args.end(), {"--out", out.string(), "--no-plot"});
  Process first_slave(session);
  Process master(master_args);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  first_slave.Signal(SIGKILL);
  first_slave.Wait();
  Process second_slave(session);
  ASSERT_EQ(master.Wait(), 0);
  EXPECT_EQ(second_slave.Wait(), 0) << "the new slave ends with the master's end frame";

  const Csv log = ReadCsv(out / "log.csv");
  ASSERT_GT(log.rows.size(), 2900u);
  std::size_t down = 0;  // the first tick the watchdog reported the link down (the first slave's death)
  while (down < log.rows.size() && !LinkDown(log.At(down, "safety_feedback_link"))) ++down;
  ASSERT_LT(down, log.rows.size());
  std::size_t rejoined_link = down;  // the first new feedback after it: the second slave's stream
  while (rejoined_link + 1 < log.rows.size() &&
         log.At(rejoined_link, "link_feedback_delivered") == log.At(down, "link_feedback_delivered")) {
    ++rejoined_link;
  }
  std::size_t re_enable = 0;  // the master tick at the scripted re-enable (t = 2 s)
  while (re_enable < log.rows.size() && log.Number(re_enable, "time_s") <= 2.0) ++re_enable;
  ASSERT_LT(rejoined_link, re_enable) << "the second slave must be back before the re-enable";
  // From the loss to the re-enable: safe stop and zero force, although the new slave's feedback flows.
  for (std::size_t r = down; r < re_enable - 1; ++r) {
    ASSERT_EQ(log.At(r, "safety_master_mode"), "safe_stop") << "row " << r;
    ASSERT_EQ(log.Number(r, "master_force_N"), 0.0) << "row " << r;
  }
  // After it: rejoining (quiet time), then engaged again by the end of the run.
  EXPECT_EQ(log.At(log.rows.size() - 1, "safety_master_mode"), "engaged");
  std::printf("slave restarted: link down at t = %.3f s, the new slave's feedback back at %.3f s, force off until "
              "the re-enable at 2 s, engaged again at the end\n",
              log.Number(down, "time_s"), log.Number(rejoined_link, "time_s"));
}

// The reference touch on the real-time clock against the same touch in process (both with the safety on, which
// changes nothing while the link holds). Tolerances: a real-time feedback arrives up to a few ticks later than in
// lock step and, on a loaded two-core machine, about a third of them a tick too late to be used (measured: 10671 of
// 16000 frames used, 3683 overruns at a load average of 5), so the felt forces, which follow the slave's force
// within a few ticks of a ms-scale touch, agree to 2 %, the slave's own (which does not depend on the feedback) to
// 2 % as well, the force tracking error to 10 % (measured 0.15 %); the jump-in is felt in both.
TEST(DistributedRealtimeTest, TheReferenceTouchOnTheWallClockReproducesTheInProcessSummary) {
  const fs::path dir = TrialDirectory("realtime-touch", 0);
  std::vector<std::string> args = SessionArgs("run", 700, "auto");
  // Not a safety test: a watchdog of 0.5 s keeps a loaded machine's scheduling gaps (42 ms seen beside two
  // builds) from stopping the touch, which would compare a safe stop with a touch.
  args.insert(args.end(), {"--transport", "dds", "--out", (dir / "dds").string(), "--no-plot", "--set",
                           "safety.watchdog_periods=500"});
  Process over_dds(args);
  ASSERT_EQ(over_dds.Wait(), 0);
  std::vector<std::string> in_process_args = {"run", std::string(NANOTELEOP_SOURCE_DIR) +
                                                         "/experiments/teleoperated_touch.yaml",
                                              "--quiet", "--no-plot", "--set", "safety.enabled=true", "--out",
                                              (dir / "in_process").string()};
  Process in_process(in_process_args);
  ASSERT_EQ(in_process.Wait(), 0);
  const auto summary = [](const fs::path& file) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const std::string a = summary(dir / "dds" / "summary.json");
  const std::string b = summary(dir / "in_process" / "summary.json");
  const auto number = [](const std::string& json, const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stod(json.substr(at + key.size() + 4));
  };
  for (const auto& [key, tolerance] : std::vector<std::pair<std::string, double>>{
           {"felt_pull_off_force_N", 0.02}, {"slave_pull_off_force_N", 0.02}, {"max_master_force_N", 0.02},
           {"force_tracking_rms_error_N", 0.10}}) {
    EXPECT_NEAR(number(a, key) / number(b, key), 1.0, tolerance) << key;
  }
  EXPECT_NE(a.find("\"jump_in_detected\": true"), std::string::npos);
  EXPECT_NE(a.find("\"clock\": \"realtime\""), std::string::npos);
  std::printf("real time vs in process: felt pull-off %.6g / %.6g N, force tracking rms %.6g / %.6g N\n",
              number(a, "felt_pull_off_force_N"), number(b, "felt_pull_off_force_N"),
              number(a, "force_tracking_rms_error_N"), number(b, "force_tracking_rms_error_N"));
}

// `nanoteleop session --slave dds`: the live loop keeps the period and the remote slave peer does not pace (it
// would otherwise sleep a second time each tick, so every tick would overrun). Over 1.5 s the session engages
// (safe start passed), the slave process's stage moves as the master commands, and the frames flow at the loop
// rate. A watchdog of 0.5 s, as above: not a safety test.
TEST(DistributedRealtimeTest, ALiveSessionDrivesTheSlaveInAnotherProcess) {
  const fs::path dir = TrialDirectory("live-session", 0);
  const std::string touch = std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/teleoperated_touch.yaml";
  const int domain = 1 + (::getpid() * 13 + 701) % 229;
  const std::vector<std::string> dds = {"--set", "dds.domain_id=" + std::to_string(domain), "--set",
                                        "dds.partition=live-" + std::to_string(::getpid()), "--set",
                                        "safety.watchdog_periods=500"};
  std::vector<std::string> slave_args = {"slave", touch, "--clock=realtime", "--quiet"};
  slave_args.insert(slave_args.end(), dds.begin(), dds.end());
  Process slave(slave_args);
  std::vector<std::string> session_args = {"session", touch, "--device", "sim", "--slave", "dds", "--duration",
                                           "1.5", "--quiet", "--out", (dir / "dds").string()};
  session_args.insert(session_args.end(), dds.begin(), dds.end());
  Process session(session_args);
  ASSERT_EQ(session.Wait(), 0);
  EXPECT_EQ(slave.Wait(), 0);
  const Csv over_dds = ReadCsv(dir / "dds" / "log.csv");
  ASSERT_GE(over_dds.rows.size(), 1000u);  // 1.5 s at 1 kHz; a loaded machine may lose some ticks to lateness
  bool engaged = false;
  double lowest_stage_m = over_dds.Number(0, "slave_position_m");
  double highest_stage_m = lowest_stage_m;
  for (std::size_t row = 0; row < over_dds.rows.size(); ++row) {
    engaged = engaged || over_dds.At(row, "safety_master_mode") == "engaged";
    lowest_stage_m = std::min(lowest_stage_m, over_dds.Number(row, "slave_position_m"));
    highest_stage_m = std::max(highest_stage_m, over_dds.Number(row, "slave_position_m"));
  }
  EXPECT_TRUE(engaged);
  EXPECT_GT(highest_stage_m - lowest_stage_m, 0.5e-9);  // the stage only moves when commanded
  std::ifstream in(dir / "dds" / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string summary = text.str();
  const std::size_t at = summary.find("\"frames_received\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GE(std::stod(summary.substr(at + 19)), 1000.0);
  EXPECT_NE(summary.find("\"clock\": \"realtime\""), std::string::npos);
  // Paced twice (by the peer too), nearly every tick would overrun its period.
  const std::size_t live = summary.find("\"live\": ");
  ASSERT_NE(live, std::string::npos);
  const std::size_t overruns = summary.find("\"overruns\": ", live);
  ASSERT_NE(overruns, std::string::npos);
  EXPECT_LT(std::stod(summary.substr(overruns + 12)), 0.1 * static_cast<double>(over_dds.rows.size()));
}

}  // namespace
}  // namespace nanoteleop::distributed
