// The local force model option in the closed loop (session/slave_side.h step 6, session/master_side.h step 4,
// docs/models.md §10.7): on a press over a delayed link the measured feedback gives the delayed force, the local model
// the force at the commanded position without delay; the slave publishes at its own rate (the tick's allocation
// count: session_test.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"
#include "session/session.h"
#include "session/touch_scenario.h"

namespace nanoteleop::session {
namespace {

constexpr double kAlphaF = 1e8;
constexpr int kDelayTicks = 150;  // 150 ms one way at 1 kHz

// The touch (approach, jump-in, press, hold; no retraction strokes) over a link delayed 150 ms each way, with the
// force-reflecting law reduced to α_f·f_T_S (no filter H_f, no virtual damping) so the felt force is the force input.
SessionParams DelayedPress(teleop::ForceFeedbackSource source) {
  TouchScenarioOptions options;
  options.retract_strokes = 0;
  options.press_hold_s = 1.0;
  SessionParams p = MakeTouchSessionParams(options);
  p.link.command.delay_s = kDelayTicks * 1e-3;
  p.link.feedback.delay_s = kDelayTicks * 1e-3;
  p.controller.force_reflecting.virtual_damping.setZero();
  p.controller.force_reflecting.force_filter.kind = teleop::ForceFilterKind::kNone;
  p.force_feedback = source;
  return p;
}

// Per tick: the slave position the master commands, the force it feeds its controller and the felt force; and what
// the slave has at the end of the tick (true force, stage reference, contact).
struct Tick {
  double p_command = 0.0;
  double force_input = 0.0;
  double felt = 0.0;
  double model_force = 0.0;
  double expected_model_force = 0.0;  // f_0 + G·(p_command − p_0) from the newest feedback the master holds
  double true_force = 0.0;
  double slave_reference = 0.0;
  bool in_contact = false;
  bool engaged = true;
};

std::vector<Tick> RunTicks(const SessionParams& params) {
  Session session(params);
  std::vector<Tick> ticks;
  ticks.reserve(session.num_ticks_total());
  while (!session.finished()) {
    const SessionSample& s = session.Step();
    const MasterSide& master = session.master();
    const teleop::SlaveFeedback& feedback = master.last_feedback();
    Tick t;
    t.p_command = master.controller_output().slave.p_ST_reference.z();
    t.force_input = params.force_feedback == teleop::ForceFeedbackSource::kLocalModel ? s.f_T_S_model[2]
                                                                                       : feedback.f_T_S[2];
    t.felt = master.controller_output().f_A_M.z();
    t.model_force = s.f_T_S_model[2];
    t.expected_model_force =
        feedback.model_force_offset[2] + feedback.model_force_gradient[2] * (t.p_command - feedback.model_anchor[2]);
    t.true_force = s.f_T_S[2];
    t.slave_reference = s.p_ST_reference[2];
    t.in_contact = s.in_contact;
    t.engaged = s.clutch_engaged;
    ticks.push_back(t);
  }
  EXPECT_EQ(session.summary().slave_failures, 0u);
  return ticks;
}

// The rms, over the ticks n of the press in repulsive contact, of (force input at n) − (true force at n + delay):
// the force the slave will have when it reaches the position commanded at n (the command arrives kDelayTicks later
// and the quasi-static slave is at its reference at the end of that tick).
double RmsAgainstTheUndelayedForce(const std::vector<Tick>& ticks, int* count) {
  double sum = 0.0;
  *count = 0;
  for (std::size_t n = 0; n + kDelayTicks < ticks.size(); ++n) {
    const Tick& later = ticks[n + kDelayTicks];
    if (!later.in_contact || later.true_force < 0.2e-9 || !ticks[n].engaged) continue;
    const double error = ticks[n].force_input - later.true_force;
    sum += error * error;
    ++*count;
  }
  return *count > 0 ? std::sqrt(sum / *count) : 0.0;
}

TEST(LocalModelSessionTest, OverADelayedLinkTheModelRendersTheForceAtTheCommandedPositionWithoutDelay) {
  const std::vector<Tick> measured = RunTicks(DelayedPress(teleop::ForceFeedbackSource::kMeasured));
  const std::vector<Tick> model = RunTicks(DelayedPress(teleop::ForceFeedbackSource::kLocalModel));
  // The slave reaches the command of tick n at tick n + delay: the pairing the comparison rests on.
  for (std::size_t n = 0; n + kDelayTicks < model.size(); n += 97) {
    EXPECT_EQ(model[n + kDelayTicks].slave_reference, model[n].p_command) << "tick " << n;
  }
  // Every tick the master renders f_0 + G·(p_ST,c − p_0) of the newest feedback, and (no filter, b_v = 0, below the
  // 3 N shaping limit) the hand feels α_f times it. Tolerance: a few ulps of the product.
  for (std::size_t n = 0; n < model.size(); ++n) {
    if (!model[n].engaged) continue;
    ASSERT_EQ(model[n].model_force, model[n].expected_model_force) << "tick " << n;
    ASSERT_NEAR(model[n].felt, kAlphaF * model[n].model_force, 1e-12 * std::abs(kAlphaF * model[n].model_force) + 1e-15)
        << "tick " << n;
  }
  int count_measured = 0;
  int count_model = 0;
  const double rms_measured = RmsAgainstTheUndelayedForce(measured, &count_measured);
  const double rms_model = RmsAgainstTheUndelayedForce(model, &count_model);
  ASSERT_GT(count_measured, 500);
  ASSERT_GT(count_model, 500);
  // Measured feedback: the force of 2·150 ms ago against the press rate. The model: linearisation error of a
  // contact whose stage slope is −k_c·k_s/(k_c + k_s) ≈ −k_c (G clamped there) plus the 16-bit sensor's 3 pN LSB.
  // Measured: 19 pN rms for the model against 516 pN for the measured force (~2500 ticks each); the bound asks the
  // model to be ten times closer, and its error to stay within a few sensor LSBs (3 pN each) plus 10 pN.
  EXPECT_LT(rms_model, 30e-12);
  EXPECT_LT(rms_model, 0.1 * rms_measured) << "model " << rms_model << " N, measured " << rms_measured << " N";
}

TEST(LocalModelSessionTest, TheSlavePublishesTheModelAtItsRateAndHoldsItInBetween) {
  SessionParams params = DelayedPress(teleop::ForceFeedbackSource::kLocalModel);
  params.link = teleop::LinkParams{};
  params.local_model.rate_hz = 100.0;  // every 10th slave tick
  Session session(params);
  // The initial feedback carries the model of the initial sample: an offset at the initial stage position.
  const teleop::SlaveFeedback& initial = session.slave().last_feedback();
  EXPECT_EQ(initial.model_timestamp_s, 0.0);
  EXPECT_EQ(initial.model_force_gradient[2], 0.0);
  EXPECT_EQ(initial.model_anchor[2], session.slave().p_ST().z());
  EXPECT_EQ(initial.model_force_offset[2], initial.f_T_S[2]);
  int publications = 0;
  double previous_timestamp = 0.0;
  for (int n = 0; n < 1500; ++n) {
    session.Step();
    const teleop::SlaveFeedback& feedback = session.slave().last_feedback();
    const double expected = std::floor((n + 1) / 10.0) * 10.0 * 1e-3;
    ASSERT_NEAR(feedback.model_timestamp_s, expected, 1e-12) << "tick " << n;
    if (feedback.model_timestamp_s != previous_timestamp) ++publications;
    previous_timestamp = feedback.model_timestamp_s;
  }
  EXPECT_EQ(publications, 150);
}

TEST(LocalModelSessionTest, OffTheModelFieldsStayZero) {
  Session session(DelayedPress(teleop::ForceFeedbackSource::kMeasured));
  session.Run(2500);
  const teleop::SlaveFeedback& feedback = session.slave().last_feedback();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(feedback.model_force_offset[static_cast<std::size_t>(i)], 0.0);
    EXPECT_EQ(feedback.model_force_gradient[static_cast<std::size_t>(i)], 0.0);
    EXPECT_EQ(session.master().local_model_force()[i], 0.0);
  }
}

TEST(LocalModelSessionTest, RefusesARateThatDoesNotDivideTheLoopRate) {
  SessionParams params = DelayedPress(teleop::ForceFeedbackSource::kLocalModel);
  params.local_model.rate_hz = 300.0;
  try {
    Session session(params);
    FAIL() << "accepted";
  } catch (const common::ValidationError& error) {
    EXPECT_EQ(std::string(error.what()),
              "session.local_model.rate_hz (300 Hz) must be a divisor of loop_rate_hz (loop_rate_hz/rate_hz an "
              "integer)");
  }
  params.local_model.rate_hz = 2000.0;
  EXPECT_THROW(Session{params}, common::ValidationError);
  // Off, the model parameters are not read.
  params.force_feedback = teleop::ForceFeedbackSource::kMeasured;
  EXPECT_NO_THROW(Session{params});
}

}  // namespace
}  // namespace nanoteleop::session
