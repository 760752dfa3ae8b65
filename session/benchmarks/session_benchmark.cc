// One closed-loop tick of the in-process session at 1 kHz: operator, HapticDevice3, force-reflecting servo,
// scaling map, passivity observer, in-process transport and the quasi-static slave with the 16-bit force sensor
// (issue bar: ≤ 5 µs and zero heap allocations). The reference touch (approach, jump-in, press, clutch-indexed
// retraction, pull-off) is replayed; the session is rebuilt outside the timed region when it ends.
// Heap allocations inside the timed ticks are counted by a replaced global operator new ("allocs_per_tick").

#include <benchmark/benchmark.h>

#include "tests/scaling/allocation_counter.h"  // first: replaces the global allocation functions

#include "session/benchmarks/session_ticks.h"
#include "session/touch_scenario.h"

namespace {

using nanoteleop::session::MakeTouchSessionParams;
using nanoteleop::session::SessionParams;
using nanoteleop::session::TouchScenarioOptions;

void BM_SessionTickQuasiStatic(benchmark::State& state) {
  nanoteleop::session::RunSessionTicks(state, MakeTouchSessionParams());
}
BENCHMARK(BM_SessionTickQuasiStatic)->Unit(benchmark::kMicrosecond);

void BM_SessionTickQuasiStaticNoisyDelayedPassivity(benchmark::State& state) {
  SessionParams params = MakeTouchSessionParams();
  params.slave.sensor_noise = true;
  params.slave.sensor.optical_lever.normal_noise_rms = 1e-3;
  params.link.command.delay_s = 5e-3;  // 5 ticks at 1 kHz
  params.link.feedback.delay_s = 5e-3;
  params.passivity_method = nanoteleop::teleop::PassivityMethod::kOnePort;
  nanoteleop::session::RunSessionTicks(state, params);
}
BENCHMARK(BM_SessionTickQuasiStaticNoisyDelayedPassivity)->Unit(benchmark::kMicrosecond);

void BM_SessionTickDynamic(benchmark::State& state) {
  TouchScenarioOptions options;
  options.slave_model = nanoteleop::simulation::SlaveModelKind::kDynamic;
  nanoteleop::session::RunSessionTicks(state, MakeTouchSessionParams(options));
}
BENCHMARK(BM_SessionTickDynamic)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
