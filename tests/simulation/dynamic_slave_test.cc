#include "simulation/dynamic_slave.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_test_params.h"
#include "simulation/force_curve.h"

namespace nanoteleop::simulation {
namespace {

// The off-default pair of sim_test_params.h.
constexpr double kA = 9e-20, kR = 12e-9, kA0 = 0.2e-9, kEStar = 70e9, kStiffness = 0.15;

ForceCurveParams ShortPress() {
  ForceCurveParams c;
  c.start = 3e-9;
  c.end = -2e-9;
  c.retract_end = 39e-9;
  c.speed = 2e-6;
  c.tick = c.output_interval = 1e-5;
  return c;
}

int ContactsMadeOnApproach(const ForceCurveResult& r, double turn_time) {
  int made = 0;
  for (const SlaveEvent& e : r.events) {
    if (e.type == SlaveEventType::kContactMade && e.time <= turn_time) ++made;
  }
  return made;
}

// DMT-M indentation under a load F (closed form): (4/3)E*√R·δ^{3/2} − AR/(6a0²) = F.
double DmtIndentation(double load) {
  return std::pow(3.0 * (load + kA * kR / (6 * kA0 * kA0)) / (4.0 * kEStar * std::sqrt(kR)), 2.0 / 3.0);
}

// Contact dissipation (issue 11): without it the DMT tip bounces after jump-in (many make/break cycles) and the
// impact indentation exceeds the indentation under the full press; with the Kelvin–Voigt contact viscosity
// η = 2e5 Pa·s (not the scenario default) the tip makes contact once and the largest indentation is the
// quasi-static DMT indentation under the largest load of the curve (closed form). The contact mode is then
// overdamped, ζ = η√a/(2√(2E*·m*)) ≈ 2.6 at a = √(Rδ), δ = 0.06 nm, m* = k_c/ω0² = 9.5e-12 kg, so the impact
// peak stays below the equilibrium. Margin 2 %: the load is read at the turn's tick, while the second-order stage
// still travels its lag v·2ζ_p/ω_p = 0.22 nm, i.e. k_c·0.22 nm = 0.03 nN more, (2/3)·0.03/(0.29 + 4.5) = 0.5 %
// more indentation.
TEST(DynamicSlaveTest, ContactViscosityStopsTheBouncingAfterJumpIn) {
  const ForceCurveParams curve = ShortPress();
  const double turn_time = (curve.start - curve.end) / curve.speed;

  DynamicSlave elastic(testing::OffDefaultSlave(0.0));
  const ForceCurveResult bouncing = RunForceCurve(elastic, curve);
  ASSERT_EQ(bouncing.status, SlaveStatus::kOk) << bouncing.message;
  DynamicSlave damped(testing::OffDefaultSlave(2e5));
  const ForceCurveResult settled = RunForceCurve(damped, curve);
  ASSERT_EQ(settled.status, SlaveStatus::kOk) << settled.message;

  // The largest load of the curve is the cantilever force at the turn.
  double max_load = 0.0;
  for (const ForceCurveSample& s : settled.samples) {
    if (s.segment == ForceCurveSegment::kApproach) max_load = std::max(max_load, s.force_N);
  }
  const double press_indentation = DmtIndentation(max_load);
  const int made_elastic = ContactsMadeOnApproach(bouncing, turn_time);
  const int made_damped = ContactsMadeOnApproach(settled, turn_time);
  std::printf("elastic: %d contacts made on approach, max indentation %.4f nm; damped: %d, %.4f nm; quasi-static "
              "under the max load %.4f nN: %.4f nm\n",
              made_elastic, bouncing.summary.max_indentation_m * 1e9, made_damped,
              settled.summary.max_indentation_m * 1e9, max_load * 1e9, press_indentation * 1e9);
  EXPECT_GE(made_elastic, 5);
  // Every event is counted whatever the tick: a 1 ms tick (2 nm of travel) holds ~100 bounces, more than a tick
  // stores (SlaveOutput::kMaxEvents), and reports the rest as dropped. Same curve, so the same total; ±2 allows a
  // grazing contact that the two step sequences resolve differently.
  EXPECT_EQ(bouncing.summary.num_events_dropped, 0);
  ForceCurveParams long_ticks = curve;
  long_ticks.tick = long_ticks.output_interval = 1e-3;
  DynamicSlave elastic_long(testing::OffDefaultSlave(0.0));
  const ForceCurveResult coarse = RunForceCurve(elastic_long, long_ticks);
  ASSERT_EQ(coarse.status, SlaveStatus::kOk) << coarse.message;
  EXPECT_GT(coarse.summary.num_events_dropped, 0);
  EXPECT_NEAR(static_cast<double>(coarse.events.size()) + static_cast<double>(coarse.summary.num_events_dropped),
              static_cast<double>(bouncing.events.size()), 2.0);
  EXPECT_GT(bouncing.summary.max_indentation_m, press_indentation);
  EXPECT_EQ(made_damped, 1);
  EXPECT_LE(settled.summary.max_indentation_m, 1.02 * press_indentation);
  // The damper acts only through ḋ: the slow retraction still releases at the full 2πRW (2 %, ForceCurveTest).
  EXPECT_NEAR(settled.summary.pull_off_force_N.value_or(0.0), kA * kR / (6 * kA0 * kA0), 0.02 * kA * kR / (6 * kA0 * kA0));
}

// DMT-M potential (closed form, F = −dU/dd): −AR/(6d) out of contact; −AR/(6a0) − (AR/(6a0²))·δ + (8/15)E*√R·δ^{5/2}
// in contact, δ = a0 − d.
double DmtPotential(double gap) {
  if (gap >= kA0) return -kA * kR / (6 * gap);
  const double delta = kA0 - gap;
  return -kA * kR / (6 * kA0) - kA * kR / (6 * kA0 * kA0) * delta +
         8.0 / 15.0 * kEStar * std::sqrt(kR) * std::pow(delta, 2.5);
}

// Energy balance of the damped impact with the base held still (ideal piezo): the mechanical energy lost,
// E = ½m*ż² + ½k_c(z − Z)² + U_DMT(d), equals the work of the two dampers, ∫η√(Rδ)·ḋ² dt + ∫c_lever·ż² dt,
// integrated by the trapezoid rule over 2 ns ticks (independent of CVODE's own error control). Trapezoid error
// ~(ω_c·Δt)²/12 ≈ 1.5e-6 on the contact oscillation; tolerance 1e-3 of the dissipated energy for the integration
// error of E (rtol 1e-9, 1e-15 m) and the kinks of √δ at the contact events.
TEST(DynamicSlaveTest, EnergyLostInContactIsTheDamperWork) {
  const double viscosity = 2e4;
  SlaveParams params = testing::OffDefaultSlave(viscosity);
  params.piezo.ideal = true;
  DynamicSlaveOptions options;
  options.relative_tolerance = 1e-9;
  options.position_tolerance = 1e-15;
  DynamicSlave slave(params, options);
  const double fold_gap = std::cbrt(kA * kR / (3 * kStiffness));
  const double z_stable = 1.52 * fold_gap;  // just above the fold piezo position 1.5·d_fold: out of contact, at rest
  const double z_hold = 1.4 * fold_gap;     // past the fold: the tip falls into contact
  SlaveOutput out;
  ASSERT_EQ(slave.Reset(z_stable, false, &out), SlaveStatus::kOk);
  ASSERT_FALSE(out.state.in_contact);
  ASSERT_EQ(slave.Advance(z_hold, 1e-9, &out), SlaveStatus::kOk);

  const double m = slave.plant().cantilever().effective_mass();
  const double c_lever = slave.plant().cantilever().damping();
  auto energy = [&](const SlaveState& s) {
    return 0.5 * m * s.tip_velocity * s.tip_velocity + 0.5 * kStiffness * s.deflection * s.deflection +
           DmtPotential(s.gap);
  };
  auto dissipation_rate = [&](const SlaveState& s) {
    const double contact = s.gap < kA0 ? viscosity * std::sqrt(kR * (kA0 - s.gap)) : 0.0;
    return (contact + c_lever) * s.tip_velocity * s.tip_velocity;
  };
  const double e0 = energy(out.state);
  double rate = dissipation_rate(out.state);
  double work = 0.0;
  const double dt = 2e-9;
  int contacts = 0;
  for (int i = 0; i < 60000; ++i) {  // 120 µs: the fall (≈ a lever period, 50 µs) and the ring-down in contact
    ASSERT_EQ(slave.Advance(z_hold, dt, &out), SlaveStatus::kOk);
    const double next = dissipation_rate(out.state);
    work += 0.5 * dt * (rate + next);
    rate = next;
    for (int j = 0; j < out.num_events; ++j) {
      if (out.events[static_cast<std::size_t>(j)].type == SlaveEventType::kContactMade) ++contacts;
    }
  }
  const double lost = e0 - energy(out.state);
  std::printf("energy lost %.6e J, damper work %.6e J, %d contacts made\n", lost, work, contacts);
  EXPECT_TRUE(out.state.in_contact);
  EXPECT_GT(lost, 0.0);
  EXPECT_NEAR(lost, work, 1e-3 * work);
}

}  // namespace
}  // namespace nanoteleop::simulation
