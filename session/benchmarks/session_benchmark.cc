// One closed-loop tick of the in-process session at 1 kHz: operator, HapticDevice3, force-reflecting servo,
// scaling map, passivity observer, in-process transport and the quasi-static slave with the 16-bit force sensor
// (issue bar: ≤ 5 µs and zero heap allocations). The reference touch (approach, jump-in, press, clutch-indexed
// retraction, pull-off) is replayed; the session is rebuilt outside the timed region when it ends.
// Heap allocations inside the timed ticks are counted by a replaced global operator new ("allocs_per_tick").

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "session/touch_scenario.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC's -Wmismatched-new-delete misfires when these replacements are inlined into this file's new/delete pairs.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using nanoteleop::session::MakeTouchSessionParams;
using nanoteleop::session::Session;
using nanoteleop::session::SessionParams;
using nanoteleop::session::TouchScenarioOptions;

void RunTicks(benchmark::State& state, const SessionParams& params) {
  auto session = std::make_unique<Session>(params);
  long allocations = 0;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    if (session->finished()) {
      state.PauseTiming();
      session = std::make_unique<Session>(params);
      state.ResumeTiming();
    }
    const long before = g_allocations.load(std::memory_order_relaxed);
    benchmark::DoNotOptimize(session->Step());
    allocations += g_allocations.load(std::memory_order_relaxed) - before;
    ++ticks;
  }
  state.counters["allocs_per_tick"] = ticks > 0 ? static_cast<double>(allocations) / static_cast<double>(ticks) : 0.0;
  state.counters["allocs_total"] = static_cast<double>(allocations);
}

void BM_SessionTickQuasiStatic(benchmark::State& state) {
  RunTicks(state, MakeTouchSessionParams());
}
BENCHMARK(BM_SessionTickQuasiStatic)->Unit(benchmark::kMicrosecond);

void BM_SessionTickQuasiStaticNoisyDelayedPassivity(benchmark::State& state) {
  SessionParams params = MakeTouchSessionParams();
  params.slave.sensor_noise = true;
  params.slave.sensor.optical_lever.normal_noise_rms = 1e-3;
  params.link.command.delay_s = 5e-3;  // 5 ticks at 1 kHz
  params.link.feedback.delay_s = 5e-3;
  params.passivity_controller = true;
  RunTicks(state, params);
}
BENCHMARK(BM_SessionTickQuasiStaticNoisyDelayedPassivity)->Unit(benchmark::kMicrosecond);

void BM_SessionTickDynamic(benchmark::State& state) {
  TouchScenarioOptions options;
  options.slave_model = nanoteleop::simulation::SlaveModelKind::kDynamic;
  RunTicks(state, MakeTouchSessionParams(options));
}
BENCHMARK(BM_SessionTickDynamic)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
