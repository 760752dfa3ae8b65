// One 1 kHz teleoperation tick as `nanoteleop run` builds it (assembly::BuildTeleoperationSetup from the embedded
// default with experiment.kind = teleoperation), for every controller — force-reflecting with the position-source
// slave, the other three with the force-driven slave — with the link emulator (50 ms ± 5 ms each way, 5 % loss in
// bursts of 3) and the two-port passivity controllers on (passivity.method = two_port), and force-reflecting and
// four-channel again with the local force model option (controller.force_feedback = local_model). Issue 13's bar:
// ≤ 5 µs and zero heap allocations per tick (docs/performance.md). The session is rebuilt outside the timed region
// when its script ends; allocations inside
// the timed ticks are counted by the replaced global operator new ("allocs_per_tick").

#include "tests/scaling/allocation_counter.h"  // first: replaces the global allocation functions

#include <benchmark/benchmark.h>

#include <string>

#include "assembly/teleoperation_setup.h"
#include "config/scenario_schema.h"
#include "session/benchmarks/session_ticks.h"

namespace {

using nanoteleop::session::Session;
using nanoteleop::session::SessionParams;

SessionParams TickParams(const std::string& architecture, const std::string& force_feedback = "measured") {
  nanoteleop::config::Scenario scenario(nanoteleop::config::ScenarioSchema());
  for (const char* set : {"experiment.kind=teleoperation", "link.delay=50 ms", "link.jitter=5 ms",
                          "link.loss_probability=0.05", "link.loss_burst_length=3", "passivity.method=two_port"}) {
    scenario.ApplySet(set);
  }
  scenario.ApplySet("controller.architecture=" + architecture);
  scenario.ApplySet("controller.force_feedback=" + force_feedback);
  return nanoteleop::assembly::BuildTeleoperationSetup(scenario).params;
}

void BM_TeleoperationTick(benchmark::State& state, const std::string& architecture) {
  nanoteleop::session::RunSessionTicks(state, TickParams(architecture));
}

// The same tick with controller.force_feedback = local_model (docs/models.md §10.7): the slave refits its local
// force model every tick and publishes it, the master renders it at the commanded position.
void BM_TeleoperationTickLocalModel(benchmark::State& state, const std::string& architecture) {
  nanoteleop::session::RunSessionTicks(state, TickParams(architecture, "local_model"));
}

BENCHMARK_CAPTURE(BM_TeleoperationTick, force_reflecting, std::string("force_reflecting"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TeleoperationTick, position_position, std::string("position_position"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TeleoperationTick, four_channel, std::string("four_channel"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TeleoperationTick, virtual_coupling, std::string("virtual_coupling"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TeleoperationTickLocalModel, force_reflecting, std::string("force_reflecting"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TeleoperationTickLocalModel, four_channel, std::string("four_channel"))
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
