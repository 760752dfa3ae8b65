#pragma once
// The timed loop of the session tick benchmarks: steps a Session, rebuilding it outside the timed region when its
// script ends, and reports the heap allocations inside the timed ticks ("allocs_per_tick", "allocs_total") counted
// by tests/scaling/allocation_counter.h, which the including benchmark's one translation unit must include first.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>

#include "session/session.h"

namespace nanoteleop::session {

inline void RunSessionTicks(benchmark::State& state, const SessionParams& params) {
  auto session = std::make_unique<Session>(params);
  long allocations = 0;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    if (session->finished()) {
      state.PauseTiming();
      session = std::make_unique<Session>(params);
      state.ResumeTiming();
    }
    const long before = testing::g_allocation_count.load(std::memory_order_relaxed);
    benchmark::DoNotOptimize(session->Step());
    allocations += testing::g_allocation_count.load(std::memory_order_relaxed) - before;
    ++ticks;
  }
  state.counters["allocs_per_tick"] = ticks > 0 ? static_cast<double>(allocations) / static_cast<double>(ticks) : 0.0;
  state.counters["allocs_total"] = static_cast<double>(allocations);
}

}  // namespace nanoteleop::session
