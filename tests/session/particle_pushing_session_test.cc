// The optional lateral particle plant (contact/particle_pushing.h) and path-guidance fixture of session/session.h.
#include <gtest/gtest.h>

#include <cmath>

#include "common/validation.h"
#include "contact/particle_pushing.h"
#include "session/session.h"
#include "session/touch_scenario.h"
// GCC's -Wmismatched-new-delete misfires when the replaced operator new/delete are inlined into this translation
// unit's own new/delete pairs (malloc/free inside matching replacements); the pairing is correct.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include "tests/scaling/allocation_counter.h"
#pragma GCC diagnostic pop

namespace nanoteleop::session {
namespace {

using nanoteleop::testing::g_allocation_count;

constexpr double kTipHeight = 3e-9;  // stage z above the surface (gap ≈ 2.9 nm: no jump-in on 0.2 N/m)

// The reference touch session (docs/models.md §12 defaults, no meniscus, no clutch) with the stage at the push height;
// the handle starts at the origin of M, which maps onto p_ST = (x0, 0, h).
SessionParams PushingParams(double x0) {
  TouchScenarioOptions options;
  options.capillary = false;
  SessionParams p = MakeTouchSessionParams(options);
  p.master.clutch.clear();
  p.initial_p_ST = Eigen::Vector3d(x0, 0.0, kTipHeight);
  p.intention = teleop::IntentionScript(Eigen::Vector3d::Zero());
  p.duration_s = 1.0;
  return p;
}

// 14 nm Au particle on Si, Si tip, menisci at both contacts: sliding at h = 3 nm (F_slide 1.41 nN < F_roll 2.2 nN).
contact::ParticlePushingParams AuOnSi() {
  contact::ParticlePushingSetup setup;
  setup.capillary = true;
  return contact::MakeParticlePushingParams(setup);
}

// Pushing along +x at constant speed: once the threshold is reached the particle slides, the push stays at the
// sliding force of the model (the gap changes F_slide not at all: it depends on the load only), the reaction
// f_T_S = (−F_slide, 0) reaches the hand as α_f·f_T_S.x − b_v·v (force-reflecting servo): over 0.4 s of pushing the
// mean felt force equals that of the mean tip force and handle velocity within 0.5 % of α_f·F_slide (one tick of
// delay and the 200 Hz filter at the window's ends; the quantised velocity estimate averages out). Between the
// 0.55 nm command steps of the encoder the stage's second-order overshoot (4.6 %) briefly unloads the contact, so
// the mean push is a few per cent below F_slide. The particle ends trailing the tip axis by ρ_c − F_c/k_lat (up to
// the stage's rest error, < 0.1 nm).
TEST(SessionParticlePushingTest, PushedParticleSlidesAtTheModelThreshold) {
  const contact::ParticlePushingParams model = AuOnSi();
  const contact::PushingThresholds t = contact::CalcPushingThresholds(model, kTipHeight);
  ASSERT_EQ(t.mode, contact::PushingMode::kSliding);
  const double x0 = -t.contact_distance - 2e-9;
  SessionParams p = PushingParams(x0);
  p.slave.particle.enabled = true;
  p.slave.particle.model = model;
  p.slave.particle.initial_p_PS = Eigen::Vector2d::Zero();
  // 30 nm at the tip = 3 mm at the hand in 1.5 s (20 nm/s mean), then hold.
  teleop::IntentionScript script(Eigen::Vector3d::Zero());
  script.Hold(0.2).Approach(Eigen::Vector3d(3e-3, 0.0, 0.0), 1.5).Hold(0.5);
  p.intention = script;
  p.duration_s = 0.0;
  Session session(p);
  double max_push = 0.0;
  bool slid = false;
  double felt_sum = 0.0;
  double push_sum = 0.0;
  int felt_count = 0;
  double x_begin = 0.0;
  double x_end = 0.0;
  while (!session.finished()) {
    const SessionSample& s = session.Step();
    max_push = std::max(max_push, s.push_force_N);
    if (s.pushing_mode == static_cast<int>(contact::PushingMode::kSliding)) {
      slid = true;
      EXPECT_NEAR(s.push_force_N, t.sliding_force, 1e-12 * t.sliding_force);
      EXPECT_NEAR(s.f_T_S[0], -t.sliding_force, 1e-12 * t.sliding_force);
      EXPECT_NEAR(s.f_T_S[1], 0.0, 1e-15);
    }
    if (s.time_s > 1.0 && s.time_s <= 1.4) {
      if (felt_count == 0) x_begin = s.p_MH[0];
      x_end = s.p_MH[0];
      felt_sum += s.f_H_M[0];
      push_sum += s.f_T_S[0];
      ++felt_count;
    }
  }
  EXPECT_TRUE(slid);
  EXPECT_LE(max_push, t.sliding_force * (1 + 1e-12));
  const double mean_velocity = (x_end - x_begin) / ((felt_count - 1) * 1e-3);
  EXPECT_NEAR(felt_sum / felt_count, 1e8 * push_sum / felt_count - 0.5 * mean_velocity,
              0.005 * 1e8 * t.sliding_force);
  EXPECT_NEAR(-push_sum / felt_count, t.sliding_force, 0.05 * t.sliding_force);
  const SessionSample& last = session.last_sample();
  EXPECT_NEAR(last.p_PS[0] - last.p_ST[0], t.contact_distance - t.critical_force / model.lateral_stiffness, 0.1e-9);
  EXPECT_NEAR(last.p_PS[1], 0.0, 1e-15);
  EXPECT_NEAR(session.slave().particle_state().travelled, last.p_PS[0], 1e-15);
}

// Static balance of the fixture: with the operator aiming 2 mm to the side of an x-line fixture, the hand settles
// where its static stiffness k_h = (k_a + K_p)/(1 + C/λ) = 333 N/m balances the felt fixture α_f·α_p·K = 500 N/m:
// deviation = 2 mm · k_h/(k_h + K_felt) = 0.80 mm. Tolerance 0.05 mm: one encoder quantum of the rendered
// position (0.055 mm × 500/833 = 0.033 mm) plus what is left of the settling after 1.5 s (the §12 device has no
// Coulomb friction by default).
TEST(SessionFixtureTest, PathFixturePullsTheHandTowardThePath) {
  SessionParams p = PushingParams(0.0);
  teleop::IntentionScript script(Eigen::Vector3d::Zero());
  script.Approach(Eigen::Vector3d(0.0, 2e-3, 0.0), 0.5).Hold(1.5);
  p.intention = script;
  p.duration_s = 0.0;
  const auto run = [](const SessionParams& params) {
    Session session(params);
    session.Run();
    return session.last_sample();
  };
  const SessionSample free = run(p);
  p.master.path_fixture_enabled = true;
  teleop::PathGuidanceFixture& fixture = p.master.path_fixture;
  fixture.vertex_count = 2;
  fixture.vertices_S[0] = Eigen::Vector3d(-50e-9, 0.0, kTipHeight);
  fixture.vertices_S[1] = Eigen::Vector3d(50e-9, 0.0, kTipHeight);
  fixture.stiffness = 0.5;
  fixture.damping = 1e-3;
  const SessionSample guided = run(p);
  const double hand_stiffness = 500.0 / 1.5;
  const double felt = 1e8 * 1e-5 * 0.5;
  EXPECT_NEAR(free.p_MH[1], 2e-3, 0.05e-3);
  EXPECT_NEAR(guided.p_MH[1], 2e-3 * hand_stiffness / (hand_stiffness + felt), 0.05e-3);
  // The rendered fixture force is −α_f·K·deviation along y at the tip scale (deviation = α_p·p_MH.y).
  EXPECT_NEAR(guided.f_fixture_M[1], -felt * guided.p_MH[1], felt * 0.055e-3 + 1e-3);
  EXPECT_NEAR(guided.fixture_deviation_m, 1e-5 * guided.p_MH[1], 0.6e-9);
  EXPECT_EQ(free.f_fixture_M[1], 0.0);
}

TEST(SessionParticlePushingTest, NoHeapAllocationAcrossTicks) {
  const contact::ParticlePushingParams model = AuOnSi();
  const contact::PushingThresholds t = contact::CalcPushingThresholds(model, kTipHeight);
  SessionParams p = PushingParams(-t.contact_distance - 1e-9);
  p.slave.particle.enabled = true;
  p.slave.particle.model = model;
  p.master.path_fixture_enabled = true;
  p.master.path_fixture.vertex_count = 2;
  p.master.path_fixture.vertices_S[0] = Eigen::Vector3d(-50e-9, 0.0, kTipHeight);
  p.master.path_fixture.vertices_S[1] = Eigen::Vector3d(50e-9, 0.0, kTipHeight);
  teleop::IntentionScript script(Eigen::Vector3d::Zero());
  script.Approach(Eigen::Vector3d(2e-3, 0.5e-3, 0.0), 1.0);
  p.intention = script;
  p.duration_s = 0.0;
  Session session(p);
  const long before = g_allocation_count.load();
  session.Run();
  EXPECT_EQ(g_allocation_count.load() - before, 0);
  EXPECT_GT(session.slave().particle_state().travelled, 0.0);
}

TEST(SessionParticlePushingTest, RefusesBadPlantAndFixture) {
  SessionParams p = PushingParams(0.0);
  p.slave.particle.enabled = true;
  p.slave.particle.model = AuOnSi();
  p.slave.particle.model.lateral_stiffness = -2.0;
  try {
    p.ValidateOrThrow();
    FAIL() << "expected a ValidationError";
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "particle_pushing.lateral_stiffness (-2 N/m) must be > 0");
  }
  p = PushingParams(0.0);
  p.master.path_fixture_enabled = true;
  p.master.path_fixture.vertex_count = 1;
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::session
