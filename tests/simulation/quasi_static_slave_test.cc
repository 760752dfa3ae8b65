#include "simulation/quasi_static_slave.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "common/physical_constants.h"
#include "common/validation.h"
#include "sim_test_params.h"

namespace nanoteleop::simulation {
namespace {

using testing::DmtM;

constexpr double kA = 6.5e-20, kR = 20e-9, kA0 = 0.165e-9;

struct Sweep {
  bool found = false;
  SlaveEvent event{};
  double z = 0.0;
};

// Moves Z from state->piezo_position to `target` in steps of `dz` and returns the first jump event.
Sweep SweepTo(const QuasiStaticSlave& slave, QuasiStaticState* state, double target, double dz) {
  Sweep sweep;
  const double direction = target < state->piezo_position ? -1.0 : 1.0;
  const long n = std::lround(std::abs(target - state->piezo_position) / dz);
  const double z0 = state->piezo_position;
  for (long i = 1; i <= n; ++i) {
    const double z = z0 + direction * static_cast<double>(i) * dz;
    QuasiStaticStepResult result;
    const QuasiStaticStatus status = slave.Step(z, state, &result);
    EXPECT_NE(status, QuasiStaticStatus::kNoEquilibrium) << "Z = " << z;
    if (status == QuasiStaticStatus::kNoEquilibrium) return sweep;
    for (int e = 0; e < result.num_events && !sweep.found; ++e) {
      const SlaveEvent& ev = result.events[static_cast<std::size_t>(e)];
      if (ev.type == SlaveEventType::kJumpToContact || ev.type == SlaveEventType::kJumpOffContact ||
          ev.type == SlaveEventType::kJump) {
        sweep.found = true;
        sweep.event = ev;
        sweep.z = z;
      }
    }
    // Equilibrium holds at every step: |k·δ − F(d)| ≤ r'·Δd with the solver's gap tolerance Δd = 1e-17 m +
    // 1e-13·d (QuasiStaticOptions defaults, ×2 margin), plus rounding of the force (1e-12 relative).
    const double gap_tolerance = 2 * (1e-17 + 1e-13 * std::abs(state->gap));
    EXPECT_NEAR(slave.stiffness() * state->deflection, state->force,
                (slave.stiffness() - state->gradient) * gap_tolerance + 1e-12 * std::abs(state->force));
  }
  return sweep;
}

// A DMT-M contact and a lever, with the closed forms of its jump-in fold and pull-off kink.
struct Lever {
  double hamaker, radius, modulus, stiffness;
  double FoldGap() const { return std::cbrt(hamaker * radius / (3 * stiffness)); }  // k = AR/(3d³)
  double PullOff() const { return hamaker * radius / (6 * kA0 * kA0); }             // 2πRW, W = A/(12πa0²)
};

// V2 parameters first, then others: the stiff lever (R = 7 nm, A = 3e-20 J, E* = 30 GPa, 10 N/m; its fold
// d = 0.191 nm lies just above a0) and a large soft tip.
constexpr Lever kLevers[] = {{kA, kR, 52e9, 0.1}, {3e-20, 7e-9, 30e9, 10.0}, {1.2e-19, 35e-9, 80e9, 0.37}};
// Piezo steps across 0.5 nm … 0.5 pm and grid phases (fractions of a step the sweep is shifted by).
constexpr double kSteps[] = {0.5e-9, 0.05e-9, 4.1e-12, 0.5e-12};
constexpr double kPhases[] = {0.0, 0.37, 0.81};

// The fold is located to the solver's gap tolerance Δd = gap_tolerance + relative_tolerance·d (defaults).
double FoldTolerance(double d) {
  const QuasiStaticOptions defaults;
  return defaults.gap_tolerance + defaults.relative_tolerance * d;
}

// The landing state is an equilibrium to the solver's gap tolerance (r'·Δd, ×2) plus force rounding.
void ExpectEquilibrium(double k, double gap, double deflection, double force) {
  EXPECT_NEAR(k * deflection, force, 2 * k * FoldTolerance(gap) + 1e-12 * std::abs(force) + 1e-24) << gap;
}

// V2 (docs/models.md §11): the approach branch folds where k = ∂F/∂d = AR/(3d³): d_jtc = (AR/3k)^{1/3} = 1.630 nm,
// δ = F/k = −AR/(6k·d²) = −d_jtc/2, F = −k·d_jtc/2, Z = d + |δ| = 1.5·d_jtc = 2.445 nm. The jump event reports that
// fold on every grid: the gap to Δd (above), F ∝ d⁻² to 2Δd/d, Z to rounding (Z(d) is stationary at the fold,
// its error is (3/(2d))·Δd²).
TEST(QuasiStaticSlaveTest, V2JumpToContactAtTheFoldOnAnyGrid) {
  EXPECT_NEAR(kLevers[0].FoldGap(), 1.630e-9, 0.0005e-9);
  EXPECT_NEAR(1.5 * kLevers[0].FoldGap(), 2.445e-9, 0.0005e-9);
  for (const Lever& lever : kLevers) {
    const QuasiStaticSlave slave(testing::DmtM(lever.hamaker, lever.radius, lever.modulus), lever.stiffness);
    const double k = lever.stiffness;
    const double d_jtc = lever.FoldGap();
    ASSERT_GT(d_jtc, kA0);
    const double z_jtc = 1.5 * d_jtc;
    const double tol = FoldTolerance(d_jtc);
    for (const double dz : kSteps) {
      for (const double phase : kPhases) {
        QuasiStaticState state;
        ASSERT_EQ(slave.Initialize(z_jtc + (20 + phase) * dz, false, &state), QuasiStaticStatus::kOk);
        const Sweep sweep = SweepTo(slave, &state, z_jtc - 20 * dz, dz);
        ASSERT_TRUE(sweep.found) << "k " << k << " dz " << dz;
        const SlaveEvent& e = sweep.event;
        EXPECT_EQ(e.type, SlaveEventType::kJumpToContact);
        EXPECT_FALSE(e.branch_ended_at_kink);
        EXPECT_NEAR(e.piezo_position, z_jtc, 1e-13 * z_jtc) << "k " << k << " dz " << dz << " phase " << phase;
        EXPECT_NEAR(e.gap_before, d_jtc, tol);
        EXPECT_NEAR(e.deflection_before, -d_jtc / 2, 1.01 * tol);
        EXPECT_NEAR(e.force_before, -k * d_jtc / 2, 1.01 * k * tol);
        EXPECT_LT(e.gap_after, kA0);
        ExpectEquilibrium(k, e.gap_after, e.deflection_after, e.force_after);
        EXPECT_NEAR(e.deflection_after, e.gap_after - e.piezo_position, 1e-15 * std::abs(e.piezo_position));
        EXPECT_TRUE(state.in_contact);
      }
    }
  }
}

// V3: DMT-M on a lever softer than AR/(3a0³): the contact branch ends at the kink d = a0 (∂F/∂d jumps from the
// Hertz side, ≤ 0, to AR/(3a0³) > k), where F = F_vdW(a0) = −AR/(6a0²) = −2πRW (7.96 nN for V3; 1.286 nN for the
// 10 N/m lever, whose samples used to report 1.53 nN). The jump-off is at Z = a0 + 2πRW/k (79.75 nm for V3), the
// pull-off k·|δ| equals 2πRW to rounding (a few ulps of the force and of a0 + F/k) on every grid, never above it.
TEST(QuasiStaticSlaveTest, V3PullOffAtTheContactKinkOnAnyGrid) {
  EXPECT_NEAR(kLevers[0].PullOff(), 7.96e-9, 0.005e-9);
  EXPECT_NEAR(kLevers[1].PullOff(), 1.286e-9, 0.0005e-9);
  for (const Lever& lever : kLevers) {
    const QuasiStaticSlave slave(testing::DmtM(lever.hamaker, lever.radius, lever.modulus), lever.stiffness);
    const double k = lever.stiffness;
    ASSERT_LT(k, lever.hamaker * lever.radius / (3 * kA0 * kA0 * kA0));  // soft: no fold outside contact
    const double f_po = lever.PullOff();
    const double z_po = kA0 + f_po / k;
    for (const double dz : kSteps) {
      for (const double phase : kPhases) {
        QuasiStaticState state;
        ASSERT_EQ(slave.Initialize(1.5 * lever.FoldGap() + 1e-9, false, &state), QuasiStaticStatus::kOk);
        const double z_begin = z_po - (20 + phase) * dz;
        ASSERT_TRUE(SweepTo(slave, &state, std::min(z_begin, -0.5e-9), 0.1e-9).found);  // jump-in
        ASSERT_FALSE(SweepTo(slave, &state, z_begin - 0.3e-9, 0.2e-9).found);  // ends ≤ 0.1 nm short of z_begin
        ASSERT_NE(slave.Step(z_begin, &state), QuasiStaticStatus::kNoEquilibrium);
        ASSERT_TRUE(state.in_contact);
        const Sweep off = SweepTo(slave, &state, z_begin + 40 * dz, dz);
        ASSERT_TRUE(off.found) << "k " << k << " dz " << dz;
        const SlaveEvent& e = off.event;
        EXPECT_EQ(e.type, SlaveEventType::kJumpOffContact);
        EXPECT_TRUE(e.branch_ended_at_kink);
        EXPECT_NEAR(e.gap_before, kA0, 1e-15 * kA0);
        EXPECT_NEAR(-k * e.deflection_before, f_po, 1e-13 * f_po) << "k " << k << " dz " << dz << " phase " << phase;
        EXPECT_LE(-k * e.deflection_before, f_po * (1 + 1e-13));
        EXPECT_NEAR(e.force_before, -f_po, 1e-13 * f_po);
        EXPECT_NEAR(e.piezo_position, z_po, 1e-13 * z_po);
        EXPECT_GT(e.gap_after, kA0);
        ExpectEquilibrium(k, e.gap_after, e.deflection_after, e.force_after);
        EXPECT_FALSE(state.in_contact);
      }
    }
  }
  // V3's snap-out deflection, 79.6 nm.
  EXPECT_NEAR(kLevers[0].PullOff() / 0.1, 79.6e-9, 0.05e-9);
}

// A lever stiffer than the largest vdW gradient AR/(3a0³) = 96.5 N/m never jumps: the branch crosses a0 smoothly.
TEST(QuasiStaticSlaveTest, StiffLeverHasNoJump) {
  const QuasiStaticSlave slave(DmtM(false), 200.0);
  QuasiStaticState state;
  ASSERT_EQ(slave.Initialize(2e-9, false, &state), QuasiStaticStatus::kOk);
  EXPECT_FALSE(SweepTo(slave, &state, -0.5e-9, 2e-12).found);
  EXPECT_TRUE(state.in_contact);
  EXPECT_FALSE(SweepTo(slave, &state, 2e-9, 2e-12).found);
  EXPECT_FALSE(state.in_contact);
}

// Without a jump the crossing of a0 is an event at d = a0 itself: F = F_vdW(a0) = −AR/(6a0²) (continuous there for
// DMT-M), Z = a0 − F/k; exact to rounding on a coarse grid (other parameters than V3: A = 1.2e-19 J, R = 35 nm,
// k = 400 N/m > AR/(3a0³) = 311 N/m).
TEST(QuasiStaticSlaveTest, StiffLeverContactCrossingIsAtTheContactGap) {
  const double k = 400.0, A = 1.2e-19, R = 35e-9;
  const QuasiStaticSlave slave(testing::DmtM(A, R, 80e9), k);
  const double f_a0 = A * R / (6 * kA0 * kA0);
  const double z_a0 = kA0 + f_a0 / k;  // Z = d − F/k
  for (const double start : {1e-9, 1.0137e-9}) {
    QuasiStaticState state;
    ASSERT_EQ(slave.Initialize(start, false, &state), QuasiStaticStatus::kOk);
    int made = 0, lost = 0;
    for (const double target : {-0.5e-9, 1e-9}) {
      const double dz = 0.0731e-9;
      while (std::abs(state.piezo_position - target) > 0.5 * dz) {
        QuasiStaticStepResult result;
        const double z = state.piezo_position + (target > state.piezo_position ? dz : -dz);
        ASSERT_EQ(slave.Step(z, &state, &result), QuasiStaticStatus::kOk);
        for (int i = 0; i < result.num_events; ++i) {
          const SlaveEvent& e = result.events[static_cast<std::size_t>(i)];
          ASSERT_TRUE(e.type == SlaveEventType::kContactMade || e.type == SlaveEventType::kContactLost);
          (e.type == SlaveEventType::kContactMade ? made : lost) += 1;
          EXPECT_EQ(e.gap_before, kA0);
          EXPECT_NEAR(e.force_before, -f_a0, 1e-13 * f_a0);
          EXPECT_NEAR(-k * e.deflection_before, f_a0, 1e-13 * f_a0);
          EXPECT_NEAR(e.piezo_position, z_a0, 1e-13 * kA0);
        }
      }
    }
    EXPECT_EQ(made, 1);
    EXPECT_EQ(lost, 1);
  }
}

// Reference scenario with the capillary neck (k = 0.2 N/m, RH 40 %, θ = 20°). On this lever the vdW fold
// d_jtc = (AR/3k)^{1/3} = 1.29 nm lies above the neck formation gap g_f = 1.07 nm, so the tip jumps in on vdW and
// the neck forms during the jump (same step, gap ≤ g_f). On retraction the adhesion is F_po + F0 =
// 7.96 + 17.0 = 25.0 nN (docs/models.md §8), lost at a0, and the neck ruptures on the way to the free branch.
TEST(QuasiStaticSlaveTest, CapillaryNeckHysteresis) {
  const double k = 0.2;
  const QuasiStaticSlave slave(DmtM(true), k);
  const nanophysics::CapillaryModel& cap = *slave.tip_sample().interaction().capillary();
  EXPECT_NEAR(std::cbrt(kA * kR / (3 * k)), 1.294e-9, 0.001e-9);
  QuasiStaticState state;
  ASSERT_EQ(slave.Initialize(5e-9, false, &state), QuasiStaticStatus::kOk);
  bool neck_seen = false, jump_seen = false;
  double z = state.piezo_position;
  while (z > 0.0 && !jump_seen) {
    z -= 1e-12;
    QuasiStaticStepResult r;
    ASSERT_NE(slave.Step(z, &state, &r), QuasiStaticStatus::kNoEquilibrium);
    for (int i = 0; i < r.num_events; ++i) {
      const SlaveEvent& e = r.events[static_cast<std::size_t>(i)];
      if (e.type == SlaveEventType::kNeckFormed) {
        neck_seen = true;
        EXPECT_LE(e.gap_before, cap.formation_gap());
        EXPECT_LT(e.force_after, e.force_before);  // the neck adds attraction
      }
      if (e.type == SlaveEventType::kJumpToContact) {
        jump_seen = true;
        EXPECT_NEAR(e.gap_before, std::cbrt(kA * kR / (3 * k)), FoldTolerance(1.3e-9));  // the vdW fold (V2)
      }
    }
  }
  EXPECT_TRUE(neck_seen);
  ASSERT_TRUE(jump_seen);
  EXPECT_TRUE(state.neck.formed);
  const double f_po = kA * kR / (6 * kA0 * kA0);
  const double f_total = f_po + cap.contact_force();
  EXPECT_NEAR(f_total, 25.0e-9, 0.05e-9);
  const Sweep coarse = SweepTo(slave, &state, f_total / k - 0.5e-9, 1e-10);
  EXPECT_FALSE(coarse.found);
  const Sweep off = SweepTo(slave, &state, f_total / k + 5e-9, 1e-12);
  ASSERT_TRUE(off.found);
  EXPECT_EQ(off.event.type, SlaveEventType::kJumpOffContact);
  // The contact branch ends at the kink a0 (vdW + meniscus both saturated there): exact to rounding.
  EXPECT_TRUE(off.event.branch_ended_at_kink);
  EXPECT_NEAR(-k * off.event.deflection_before, f_total, 1e-13 * f_total);
  EXPECT_FALSE(state.neck.formed);  // ruptured: the free branch lies beyond D_rup
}

// At high humidity the neck forms at g_f = r_K(cosθ1 + cosθ2) before the van der Waals fold and pulls the tip in:
// the neck event and the jump it causes are at the crossing of g_f on the branch, not at a grid point:
// d = g_f, F = F_vdW(g_f) = −AR/(6g_f²) (no neck yet), Z = g_f − F/k (rounding only), on grids 0.5 nm … 0.5 pm and
// phases, for 80 % RH (g_f = 4.4 nm) and 65 % RH on a stiffer lever.
TEST(QuasiStaticSlaveTest, NeckPullInIsAtTheFormationGapOnAnyGrid) {
  for (const auto& [humidity, k] : {std::pair{0.8, 0.2}, std::pair{0.65, 0.5}}) {
    contact::TipSampleContactParams params = DmtM(true);
    params.interaction.capillary.relative_humidity = humidity;
    const QuasiStaticSlave slave(params, k);
    const double g_f = slave.tip_sample().interaction().capillary()->formation_gap();
    ASSERT_GT(g_f, std::cbrt(kA * kR / (3 * k)));  // the neck comes first
    const double f_g = -kA * kR / (6 * g_f * g_f);
    const double z_g = g_f - f_g / k;
    for (const double dz : kSteps) {
      for (const double phase : kPhases) {
        QuasiStaticState state;
        ASSERT_EQ(slave.Initialize(z_g + (20 + phase) * dz, false, &state), QuasiStaticStatus::kOk);
        bool neck_seen = false, jump_seen = false;
        for (int i = 1; i <= 40 && !jump_seen; ++i) {
          QuasiStaticStepResult r;
          ASSERT_NE(slave.Step(z_g + (20 + phase - i) * dz, &state, &r), QuasiStaticStatus::kNoEquilibrium);
          for (int j = 0; j < r.num_events; ++j) {
            const SlaveEvent& e = r.events[static_cast<std::size_t>(j)];
            const bool neck = e.type == SlaveEventType::kNeckFormed;
            if (!neck && e.type != SlaveEventType::kJump && e.type != SlaveEventType::kJumpToContact) continue;
            (neck ? neck_seen : jump_seen) = true;
            EXPECT_EQ(e.gap_before, g_f) << "RH " << humidity << " dz " << dz << " phase " << phase;
            EXPECT_NEAR(e.force_before, f_g, 1e-13 * std::abs(f_g));
            EXPECT_NEAR(e.deflection_before, f_g / k, 1e-13 * std::abs(f_g / k));
            EXPECT_NEAR(e.piezo_position, z_g, 1e-13 * z_g);
            if (!neck) {
              EXPECT_TRUE(e.branch_ended_at_kink);
              EXPECT_LT(e.gap_after, g_f);
              ExpectEquilibrium(k, e.gap_after, e.deflection_after, e.force_after);
            }
          }
        }
        EXPECT_TRUE(neck_seen);
        EXPECT_TRUE(jump_seen);
      }
    }
  }
}

TEST(QuasiStaticSlaveTest, InvalidInputAndModel) {
  const QuasiStaticSlave slave(DmtM(false), 0.1);
  QuasiStaticState state;
  EXPECT_EQ(slave.Step(1e-9, &state), QuasiStaticStatus::kInvalidInput);  // not initialized
  ASSERT_EQ(slave.Initialize(5e-9, false, &state), QuasiStaticStatus::kOk);
  EXPECT_EQ(slave.Step(std::nan(""), &state), QuasiStaticStatus::kInvalidInput);
  EXPECT_THROW(QuasiStaticSlave(DmtM(false), -1.0), common::ValidationError);

  SlaveParams params = testing::Slave(0.1, false);
  QuasiStaticSlaveModel model(params);
  SlaveOutput out;
  ASSERT_EQ(model.Reset(5e-9, false, &out), SlaveStatus::kOk);
  EXPECT_NEAR(out.state.gap, 5e-9, 0.1e-9);  // δ = −AR/(6k·d²) = −0.09 nm
  ASSERT_EQ(model.Advance(4e-9, 1e-3, &out), SlaveStatus::kOk);
  EXPECT_DOUBLE_EQ(out.state.time, 1e-3);
  EXPECT_NEAR(out.state.piezo_velocity, -1e-6, 1e-15);
  EXPECT_EQ(model.Advance(4e-9, 0.0, &out), SlaveStatus::kInvalidInput);
  EXPECT_NE(model.failure_message().find("invalid input"), std::string_view::npos);
}

}  // namespace
}  // namespace nanoteleop::simulation
