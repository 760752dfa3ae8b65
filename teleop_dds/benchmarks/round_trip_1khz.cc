// The 1 kHz master–slave round trip over loopback between two processes (issue 14's performance bar;
// docs/performance.md, "DDS round trip at 1 kHz vs ddsperf"). Not a ctest: run by hand or by scripts/bench_dds.sh.
//
// The program starts itself a second time as the slave (posix_spawn of /proc/self/exe with the internal role
// argument `--slave`). Both processes use the real endpoints with the real-time QoS of teleop_dds (DdsParams::Clock
// ::kRealtime: BEST_EFFORT, KEEP_LAST 1, DEADLINE deadline_s; the embedded loopback-only configuration unless
// CYCLONEDDS_URI is set). The master publishes CommandFrame n at the start of period n of an absolute
// CLOCK_MONOTONIC schedule (clock_nanosleep TIMER_ABSTIME); the slave answers command n with FeedbackFrame n as soon
// as it arrives. Two ways to answer and receive, `--echo`:
//   listener (default; ddsperf's default, its listener mode): the slave answers in the endpoint's receive hook on
//     Cyclone's receive thread, and the master's receive hook stamps each answer's arrival there; the master's tick
//     thread only sends. The round trip is what the transport takes, with no application thread woken on the way.
//   thread (ddsperf's waitset mode): the slave's and the master's own threads wait for the frame (WaitFrame) and are
//     woken for it, two thread wake-ups per round trip.
// The round trip is send to receipt on CLOCK_MONOTONIC, kept per tick in arrays allocated before the first tick; a
// tick whose answer does not arrive within the period is a deadline miss, one without an answer after kLostPeriods
// periods is lost (the master goes on with the next tick: a late start catches up at once, so the run has exactly
// duration × 1 kHz ticks). Also recorded: how late the master's tick thread woke up.
//
// Reported: p50, p90, p99, p99.9 and max of the round trip in µs (1 µs bins, upper bin edge; the max exact), the
// same p50/p99 as the count-weighted mean over one-second windows (how ddsperf reports: one line a second), lost
// frames, deadline-miss ticks and rate, the DDS requested-deadline-missed counts of both readers during the ticks,
// the C++ heap allocations of both processes' tick loops (a replaced global operator new) and every malloc of the
// tick threads, Cyclone's C allocations included (tests/teleop_dds/malloc_counter.h). The last line of
// the output is one JSON object with all of it (scripts/bench_dds.sh reads it).
//
// Usage: teleop_dds_round_trip [--duration SECONDS] [--echo listener|thread]   (defaults 60, listener)
// The domain id and partition are drawn from the master's process id, so a concurrent test run is not disturbed.

#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "tests/scaling/allocation_counter.h"  // first: replaces the global allocation functions
#include "tests/teleop_dds/malloc_counter.h"     // replaces malloc, calloc and realloc

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "common/error.h"
#include "teleop_dds/endpoint.h"

extern char** environ;

namespace nanoteleop::teleop_dds {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;  // 1 kHz, the haptic rate
constexpr int kLostPeriods = 10;                // an answer not in after this many periods is lost
constexpr std::int64_t kWindowTicks = 1000;     // one second at 1 kHz: ddsperf's reporting interval
constexpr std::size_t kHistogramBins = 50'000;  // 1 µs bins up to 50 ms, then one overflow bin
constexpr int kWarmupTicks = 100;               // paced like the others, not measured
constexpr double kPeerTimeout_s = 30.0;
constexpr double kSlaveIdleTimeout_s = 2.0;     // the slave ends when no command came for this long

std::int64_t MonotonicNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

void SleepUntil(std::int64_t time_ns) noexcept {
  const timespec until{static_cast<time_t>(time_ns / 1'000'000'000), static_cast<long>(time_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
  }
}

// Durations in 1 µs bins; Add neither allocates nor throws.
class Histogram {
 public:
  Histogram() : counts_(kHistogramBins + 1, 0) {}

  void Add(std::int64_t ns) noexcept {
    const auto bin = static_cast<std::size_t>(std::max<std::int64_t>(0, ns / 1000));
    ++counts_[std::min(bin, kHistogramBins)];
    ++count_;
    max_ns_ = std::max(max_ns_, ns);
  }
  void Clear() noexcept {
    std::fill(counts_.begin(), counts_.end(), 0);
    count_ = 0;
    max_ns_ = 0;
  }
  std::int64_t count() const noexcept { return count_; }
  double max_us() const noexcept { return static_cast<double>(max_ns_) * 1e-3; }

  /// The upper edge of the bin holding the ceil(q·count)-th smallest value, µs (the max beyond the last bin).
  double QuantileUs(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const auto rank = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_))));
    std::int64_t seen = 0;
    for (std::size_t bin = 0; bin < kHistogramBins; ++bin) {
      seen += counts_[bin];
      if (seen >= rank) return static_cast<double>(bin + 1);
    }
    return max_us();
  }

 private:
  std::vector<std::int64_t> counts_;
  std::int64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

// The count-weighted mean of a quantile over the windows: what averaging ddsperf's one-second lines gives.
class WindowedQuantiles {
 public:
  void AddWindow(const Histogram& window) noexcept {
    const auto n = static_cast<double>(window.count());
    p50_sum_ += n * window.QuantileUs(0.50);
    p99_sum_ += n * window.QuantileUs(0.99);
    count_ += n;
  }
  double p50_us() const noexcept { return count_ > 0 ? p50_sum_ / count_ : 0.0; }
  double p99_us() const noexcept { return count_ > 0 ? p99_sum_ / count_ : 0.0; }

 private:
  double p50_sum_ = 0.0;
  double p99_sum_ = 0.0;
  double count_ = 0.0;
};

DdsParams RoundTripParams(std::uint32_t domain_id, std::string partition) {
  DdsParams params;
  params.domain_id = domain_id;
  params.partition = std::move(partition);
  params.clock = DdsParams::Clock::kRealtime;
  return params;
}

template <typename Endpoint>
void FindPeer(Endpoint& endpoint, std::string_view who) {
  endpoint.Announce(Announcement{});
  Announcement peer;
  if (endpoint.WaitForPeer(kPeerTimeout_s, &peer) != WaitStatus::kReceived) {
    throw common::Error(std::string(who) + ": the peer did not appear within " +
                                    std::to_string(kPeerTimeout_s) + " s");
  }
}

// What the slave reports to the master on its stdout when its loop ends: one line of four numbers.
struct SlaveReport {
  long long answered = 0;
  long long allocations = 0;
  long long mallocs = 0;
  long long dds_deadline_misses = 0;
  long long frames_stale = 0;
};

enum class Echo { kListener, kThread };

Echo ParseEcho(std::string_view text) {
  if (text == "listener") return Echo::kListener;
  if (text == "thread") return Echo::kThread;
  throw common::ValidationError("--echo (" + std::string(text) + ") must be one of listener, thread");
}

std::string_view EchoName(Echo echo) { return echo == Echo::kListener ? "listener" : "thread"; }

// The slave's answer on Cyclone's receive thread (Echo::kListener). Its mallocs are counted on that thread.
struct ListenerEcho {
  SlaveEndpoint* endpoint = nullptr;
  FeedbackFrame feedback{};
  std::atomic<long long> answered{0};
  std::atomic<long long> mallocs{0};
  std::atomic<std::uint64_t> last_tick{0};

  static void Answer(const CommandFrame& command, void* context) noexcept {
    auto* echo = static_cast<ListenerEcho*>(context);
    echo->feedback.tick = command.tick;
    echo->feedback.record.ticks_done = command.tick;
    const bool measured = command.tick >= static_cast<std::uint64_t>(kWarmupTicks);
    const long before = nanoteleop::testing::t_mallocs;
    nanoteleop::testing::t_count_mallocs = measured;
    echo->endpoint->Publish(echo->feedback);
    nanoteleop::testing::t_count_mallocs = false;
    echo->mallocs.fetch_add(nanoteleop::testing::t_mallocs - before, std::memory_order_relaxed);
    echo->last_tick.store(command.tick, std::memory_order_relaxed);
    echo->answered.fetch_add(1, std::memory_order_release);
  }
};

// The slave of Echo::kListener: its thread only watches the count of answers, until the last tick or
// kSlaveIdleTimeout_s without one.
int RunListenerSlave(SlaveEndpoint& slave, std::uint64_t ticks) {
  ListenerEcho echo;
  echo.endpoint = &slave;
  slave.SetReceiveHook(&ListenerEcho::Answer, &echo);
  FindPeer(slave, "slave");
  const std::uint64_t misses_before = slave.counters().deadline_misses;
  long long allocations_before = -1;
  long long last_answered = -1;
  auto last_change = std::chrono::steady_clock::now();
  while (echo.last_tick.load() + 1 < ticks) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const long long answered = echo.answered.load(std::memory_order_acquire);
    if (allocations_before < 0 && echo.last_tick.load() >= static_cast<std::uint64_t>(kWarmupTicks)) {
      allocations_before = nanoteleop::testing::g_allocation_count.load();
    }
    if (answered != last_answered) {
      last_answered = answered;
      last_change = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_change >
               std::chrono::duration<double>(kSlaveIdleTimeout_s)) {
      break;
    }
  }
  slave.SetReceiveHook(nullptr, nullptr);
  SlaveReport report;
  report.answered = echo.answered.load();
  report.allocations =
      allocations_before < 0 ? 0 : nanoteleop::testing::g_allocation_count.load() - allocations_before;
  report.mallocs = echo.mallocs.load();
  report.dds_deadline_misses = static_cast<long long>(slave.counters().deadline_misses - misses_before);
  report.frames_stale = static_cast<long long>(slave.counters().frames_stale);
  std::printf("%lld %lld %lld %lld %lld\n", report.answered, report.allocations, report.mallocs,
              report.dds_deadline_misses, report.frames_stale);
  return 0;
}

// The slave of Echo::kThread: answers every command with the feedback of its tick until the last tick or
// kSlaveIdleTimeout_s of silence.
int RunSlave(std::uint32_t domain_id, const std::string& partition, std::uint64_t ticks, Echo echo) {
  SlaveEndpoint slave(RoundTripParams(domain_id, partition));
  if (echo == Echo::kListener) return RunListenerSlave(slave, ticks);
  FindPeer(slave, "slave");
  CommandFrame command;
  FeedbackFrame feedback{};
  SlaveReport report;
  const std::uint64_t misses_before = slave.counters().deadline_misses;
  const long allocations_before = nanoteleop::testing::g_allocation_count.load();
  nanoteleop::testing::t_count_mallocs = true;
  std::uint64_t next_tick = 0;
  for (;;) {
    const WaitStatus status = slave.WaitFrame(next_tick, kSlaveIdleTimeout_s, &command);
    if (status != WaitStatus::kReceived && status != WaitStatus::kUnexpectedTick) break;
    feedback.tick = command.tick;
    feedback.record.ticks_done = command.tick;
    slave.Publish(feedback);
    ++report.answered;
    next_tick = command.tick + 1;
    if (next_tick == ticks) break;
  }
  nanoteleop::testing::t_count_mallocs = false;
  report.allocations = nanoteleop::testing::g_allocation_count.load() - allocations_before;
  report.mallocs = nanoteleop::testing::t_mallocs;
  report.dds_deadline_misses = static_cast<long long>(slave.counters().deadline_misses - misses_before);
  report.frames_stale = static_cast<long long>(slave.counters().frames_stale);
  std::printf("%lld %lld %lld %lld %lld\n", report.answered, report.allocations, report.mallocs,
              report.dds_deadline_misses, report.frames_stale);
  return 0;
}

// The slave process, its stdout a pipe to the master. The destructor kills and reaps a slave still running.
class SlaveProcess {
 public:
  SlaveProcess(std::uint32_t domain_id, const std::string& partition, std::uint64_t ticks, Echo echo) {
    int fds[2];
    if (::pipe(fds) != 0) throw common::Error("teleop_dds_round_trip: pipe failed");
    std::vector<std::string> args = {"teleop_dds_round_trip", "--slave", std::to_string(domain_id), partition,
                                     std::to_string(ticks), std::string(EchoName(echo))};
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    const int error = posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (error != 0) {
      ::close(fds[0]);
      throw common::Error("teleop_dds_round_trip: cannot start the slave process: " +
                                      std::to_string(error));
    }
    report_fd_ = fds[0];
  }
  SlaveProcess(const SlaveProcess&) = delete;
  SlaveProcess& operator=(const SlaveProcess&) = delete;
  ~SlaveProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      Wait();
    }
    if (report_fd_ >= 0) ::close(report_fd_);
  }

  /// Reads the slave's report and reaps it; throws common::Error when it failed.
  SlaveReport Finish() {
    std::string text;
    char buffer[256];
    for (ssize_t n; (n = ::read(report_fd_, buffer, sizeof buffer)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
    }
    const int exit_code = Wait();
    SlaveReport report;
    if (exit_code != 0 ||
        std::sscanf(text.c_str(), "%lld %lld %lld %lld %lld", &report.answered, &report.allocations, &report.mallocs,
                    &report.dds_deadline_misses, &report.frames_stale) != 5) {
      throw common::Error("teleop_dds_round_trip: the slave failed (exit code " +
                                      std::to_string(exit_code) + ", report \"" + text + "\")");
    }
    return report;
  }

 private:
  int Wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  pid_t pid_ = -1;
  int report_fd_ = -1;
};

// The master's receive hook of Echo::kListener: stamps each answer's arrival on Cyclone's receive thread.
struct Receipts {
  std::vector<std::atomic<std::int64_t>> receipt_ns;

  static void Stamp(const FeedbackFrame& feedback, void* context) noexcept {
    auto* receipts = static_cast<Receipts*>(context);
    if (feedback.tick >= receipts->receipt_ns.size()) return;
    std::int64_t none = 0;
    receipts->receipt_ns[feedback.tick].compare_exchange_strong(none, MonotonicNs(), std::memory_order_relaxed);
  }
};

int RunMaster(double duration_s, Echo echo) {
  const auto ticks = static_cast<std::uint64_t>(std::llround(duration_s * 1e9 / static_cast<double>(kPeriod_ns)));
  const auto domain_id = static_cast<std::uint32_t>(1 + ::getpid() % 230);
  const std::string partition = "nanoteleop-round-trip-" + std::to_string(::getpid());
  const std::uint64_t total_ticks = ticks + kWarmupTicks;
  SlaveProcess slave_process(domain_id, partition, total_ticks, echo);
  MasterEndpoint master(RoundTripParams(domain_id, partition));
  Receipts receipts{std::vector<std::atomic<std::int64_t>>(total_ticks)};
  std::vector<std::int64_t> send_ns(total_ticks, 0);
  if (echo == Echo::kListener) master.SetReceiveHook(&Receipts::Stamp, &receipts);
  FindPeer(master, "master");

  Histogram round_trip;
  Histogram window;
  Histogram wakeup_lateness;
  WindowedQuantiles windowed;
  long long lost = 0;
  long long deadline_miss_ticks = 0;
  CommandFrame command{};
  FeedbackFrame feedback;
  const double lost_timeout_s = kLostPeriods * static_cast<double>(kPeriod_ns) * 1e-9;
  std::uint64_t misses_before = 0;
  long allocations_before = 0;
  // One measured tick's round trip (or its loss) into the histograms and counts.
  const auto account = [&](std::uint64_t tick, bool received, std::int64_t elapsed_ns) {
    if (received && elapsed_ns <= kLostPeriods * kPeriod_ns) {
      round_trip.Add(elapsed_ns);
      window.Add(elapsed_ns);
      if (elapsed_ns > kPeriod_ns) ++deadline_miss_ticks;
    } else {
      ++lost;
      ++deadline_miss_ticks;
    }
    if ((tick + 1 - kWarmupTicks) % kWindowTicks == 0) {
      windowed.AddWindow(window);
      window.Clear();
    }
  };
  std::int64_t next_ns = MonotonicNs() + kPeriod_ns;
  for (std::uint64_t tick = 0; tick < total_ticks; ++tick, next_ns += kPeriod_ns) {
    const bool measured = tick >= static_cast<std::uint64_t>(kWarmupTicks);
    if (tick == static_cast<std::uint64_t>(kWarmupTicks)) {
      misses_before = master.counters().deadline_misses;
      allocations_before = nanoteleop::testing::g_allocation_count.load();
      nanoteleop::testing::t_count_mallocs = true;
    }
    SleepUntil(next_ns);
    const std::int64_t start_ns = MonotonicNs();
    if (measured) wakeup_lateness.Add(start_ns - next_ns);
    command.tick = tick;
    command.command.sequence = tick;
    send_ns[tick] = start_ns;
    master.Publish(command);
    if (echo == Echo::kListener) continue;
    const WaitStatus status = master.WaitFrame(tick, lost_timeout_s, &feedback);
    if (measured) account(tick, status == WaitStatus::kReceived, MonotonicNs() - start_ns);
  }
  if (echo == Echo::kListener) {
    SleepUntil(next_ns + kLostPeriods * kPeriod_ns);  // the last answers' time to arrive
    master.SetReceiveHook(nullptr, nullptr);
    for (std::uint64_t tick = kWarmupTicks; tick < total_ticks; ++tick) {
      const std::int64_t receipt = receipts.receipt_ns[tick].load(std::memory_order_relaxed);
      account(tick, receipt != 0, receipt - send_ns[tick]);
    }
  }
  nanoteleop::testing::t_count_mallocs = false;
  const long allocations = nanoteleop::testing::g_allocation_count.load() - allocations_before;
  const std::uint64_t dds_misses = master.counters().deadline_misses - misses_before;
  const SlaveReport slave = slave_process.Finish();

  const double miss_rate = static_cast<double>(deadline_miss_ticks) / static_cast<double>(ticks);
  std::printf("teleop_dds round trip, two processes, real-time QoS, %llu ticks at 1 kHz (%g s), echo on the %s\n",
              static_cast<unsigned long long>(ticks), duration_s,
              echo == Echo::kListener ? "receive thread (listener)" : "tick threads (thread)");
  std::printf("  round trip us: p50 %.0f  p90 %.0f  p99 %.0f  p99.9 %.0f  max %.1f"
              "  (1 s windows: p50 %.1f, p99 %.1f)\n",
              round_trip.QuantileUs(0.50), round_trip.QuantileUs(0.90), round_trip.QuantileUs(0.99),
              round_trip.QuantileUs(0.999), round_trip.max_us(), windowed.p50_us(), windowed.p99_us());
  std::printf("  master wake-up lateness us: p50 %.0f  p99 %.0f  max %.1f\n", wakeup_lateness.QuantileUs(0.50),
              wakeup_lateness.QuantileUs(0.99), wakeup_lateness.max_us());
  std::printf("  lost %lld, deadline misses %lld ticks (%.4f %%), DDS deadline misses master %llu slave %lld\n", lost,
              deadline_miss_ticks, 100.0 * miss_rate, static_cast<unsigned long long>(dds_misses),
              slave.dds_deadline_misses);
  std::printf("  allocations in the tick loops: C++ master %ld, slave %lld; mallocs (Cyclone's too) master %ld, "
              "slave %lld\n", allocations, slave.allocations, nanoteleop::testing::t_mallocs, slave.mallocs);
  std::printf(
      "{\"benchmark\": \"teleop_dds_round_trip\", \"echo\": \"%s\", \"duration_s\": %g, \"ticks\": %llu, \"period_us\": %lld, "
      "\"p50_us\": %.0f, \"p90_us\": %.0f, \"p99_us\": %.0f, \"p999_us\": %.0f, \"max_us\": %.1f, "
      "\"window_p50_us\": %.1f, \"window_p99_us\": %.1f, \"wakeup_p99_us\": %.0f, \"wakeup_max_us\": %.1f, "
      "\"lost\": %lld, \"deadline_miss_ticks\": %lld, \"deadline_miss_rate\": %.6f, "
      "\"dds_deadline_misses_master\": %llu, \"dds_deadline_misses_slave\": %lld, \"slave_answered\": %lld, "
      "\"allocations_master\": %ld, \"allocations_slave\": %lld, \"allocations_per_tick\": %.6f, "
      "\"mallocs_master\": %ld, \"mallocs_slave\": %lld}\n",
      std::string(EchoName(echo)).c_str(), duration_s, static_cast<unsigned long long>(ticks),
      static_cast<long long>(kPeriod_ns / 1000),
      round_trip.QuantileUs(0.50), round_trip.QuantileUs(0.90), round_trip.QuantileUs(0.99),
      round_trip.QuantileUs(0.999), round_trip.max_us(), windowed.p50_us(), windowed.p99_us(),
      wakeup_lateness.QuantileUs(0.99), wakeup_lateness.max_us(), lost, deadline_miss_ticks, miss_rate,
      static_cast<unsigned long long>(dds_misses), slave.dds_deadline_misses, slave.answered, allocations,
      slave.allocations,
      static_cast<double>(allocations + slave.allocations) / static_cast<double>(ticks),
      nanoteleop::testing::t_mallocs, slave.mallocs);
  return 0;
}

double ParseDuration(std::string_view text) {
  char* end = nullptr;
  const std::string value(text);
  const double duration_s = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !(duration_s >= 1.0 && duration_s <= 3600.0)) {
    throw common::ValidationError("--duration (" + value + ") must be a number of seconds, 1 to 3600");
  }
  return duration_s;
}

// `--slave DOMAIN PARTITION TICKS ECHO` is the internal role argument of the spawned slave.
int Main(const std::vector<std::string_view>& args) {
  if (args.size() == 5 && args[0] == "--slave") {
    return RunSlave(static_cast<std::uint32_t>(std::stoul(std::string(args[1]))), std::string(args[2]),
                    std::stoull(std::string(args[3])), ParseEcho(args[4]));
  }
  double duration_s = 60.0;
  Echo echo = Echo::kListener;
  for (std::size_t i = 0; i < args.size(); i += 2) {
    if (i + 1 < args.size() && args[i] == "--duration") {
      duration_s = ParseDuration(args[i + 1]);
    } else if (i + 1 < args.size() && args[i] == "--echo") {
      echo = ParseEcho(args[i + 1]);
    } else {
      throw common::ValidationError(
          "usage: teleop_dds_round_trip [--duration SECONDS] [--echo listener|thread] (defaults 60, listener)");
    }
  }
  return RunMaster(duration_s, echo);
}

}  // namespace
}  // namespace nanoteleop::teleop_dds

int main(int argc, char** argv) {
  try {
    return nanoteleop::teleop_dds::Main(std::vector<std::string_view>(argv + 1, argv + argc));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "teleop_dds_round_trip: %s\n", error.what());
    return 1;
  }
}
