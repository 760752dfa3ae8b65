// Benchmarks of the slave models (not a ctest; run build/simulation/simulation_benchmarks).
//   BM_DynamicReferenceCurve: real-time factor of the dynamic reference approach–retract: k = 0.2 N/m, f0 = 13 kHz,
//     Q = 50, R = 20 nm, DMT-M + capillary (RH 40 %, θ = 20°), 1 µm/s from 20 nm down to a 5 nN trigger and back
//     to 150 nm (beyond the ≈125 nm capillary pull-off), at a given tick (1 ms = the haptic rate) and tolerances.
//   BM_QuasiStaticStep: one quasi-static Step (continuation, no jump) out of and in contact.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "contact/tip_sample_contact.h"
#include "simulation/dynamic_slave.h"
#include "simulation/force_curve.h"
#include "simulation/quasi_static_slave.h"

namespace nanoteleop::simulation {
namespace {

contact::TipSampleContactParams Reference() {
  contact::TipSampleContactParams p;
  p.interaction.van_der_waals.hamaker_constant = 6.5e-20;
  p.interaction.SetTipRadius(20e-9);
  p.interaction.SetContactDistance(0.165e-9);
  p.interaction.capillary_enabled = true;
  p.contact.model = contact::ContactModel::kHertz;  // DMT-M
  p.contact.reduced_modulus = 52e9;
  p.contact.effective_radius = 20e-9;
  return p;
}

SlaveParams ReferenceSlave() {
  SlaveParams p;
  p.tip_sample = Reference();
  p.cantilever.stiffness = 0.2;
  p.cantilever.resonance_frequency = 13e3;
  p.cantilever.quality_factor = 50.0;
  return p;
}

ForceCurveParams ReferenceCurve(double tick) {
  ForceCurveParams c;
  c.start = 20e-9;
  c.end = -50e-9;
  c.trigger_force = 5e-9;
  c.retract_end = 150e-9;
  c.speed = 1e-6;
  c.tick = tick;
  c.output_interval = std::max(tick, 1e-4);
  return c;
}

// Args: tick in µs, rtol exponent (−7 → 1e-7), position tolerance exponent (−13 → 1e-13 m), max BDF order.
void BM_DynamicReferenceCurve(benchmark::State& state) {
  DynamicSlaveOptions options;
  options.relative_tolerance = std::pow(10.0, static_cast<double>(state.range(1)));
  options.position_tolerance = std::pow(10.0, static_cast<double>(state.range(2)));
  options.max_order = static_cast<int>(state.range(3));
  const ForceCurveParams curve = ReferenceCurve(static_cast<double>(state.range(0)) * 1e-6);
  double simulated = 0.0, wall = 0.0, pull_off = 0.0;
  long steps = 0, ticks = 0, failures = 0;
  for (auto _ : state) {
    DynamicSlave slave(ReferenceSlave(), options);
    const ForceCurveResult r = RunForceCurve(slave, curve);
    if (r.status != SlaveStatus::kOk) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    simulated += r.summary.simulated_time_s;
    wall += r.summary.wall_time_s;
    pull_off = r.summary.pull_off_force_N.value_or(0.0);
    steps += slave.integrator_summary().num_steps;
    failures += slave.integrator_summary().num_error_test_failures;
    ticks += r.summary.num_ticks;
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["steps_per_sim_ms"] = static_cast<double>(steps) / (simulated * 1e3);
  state.counters["us_per_tick"] = wall / static_cast<double>(ticks) * 1e6;
  state.counters["pull_off_nN"] = pull_off * 1e9;
  state.counters["etf"] = static_cast<double>(failures) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DynamicReferenceCurve)
    ->ArgNames({"tick_us", "rtol_exp", "atol_exp", "max_order"})
    ->Args({1000, -7, -13, 2})
    ->Args({1000, -6, -12, 2})
    ->Args({10, -7, -13, 2})
    ->Args({1000, -7, -13, 5})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// Args: 0 = out of contact (approach at 10 nm), 1 = in contact (pressing at −5 nm). Each iteration moves Z by
// ±1e-12 m (1 µm/s at 1 kHz) back and forth, so the branch is followed without jumps.
void BM_QuasiStaticStep(benchmark::State& state) {
  const QuasiStaticSlave slave(Reference(), 0.2);
  QuasiStaticState s;
  const bool contact = state.range(0) == 1;
  const double z0 = contact ? -5e-9 : 10e-9;
  if (slave.Initialize(z0, contact, &s) != QuasiStaticStatus::kOk) {
    state.SkipWithError("no equilibrium");
    return;
  }
  long i = 0;
  for (auto _ : state) {
    const double z = z0 + 1e-12 * static_cast<double>(i % 200 < 100 ? i % 100 : 100 - i % 100);
    benchmark::DoNotOptimize(slave.Step(z, &s));
    ++i;
  }
  state.counters["in_contact"] = s.in_contact ? 1 : 0;
}
BENCHMARK(BM_QuasiStaticStep)->Arg(0)->Arg(1);

}  // namespace
}  // namespace nanoteleop::simulation

BENCHMARK_MAIN();
