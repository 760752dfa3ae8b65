// The safety logic in the in-process session (docs/safety.md): an emulated outage drives both sides to their safe
// states through the watchdogs, force returns only through the re-enable path, and the master side's public inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "session/master_side.h"
#include "session/session.h"
#include "session/slave_side.h"
#include "session/touch_scenario.h"
#include "teleop/transport.h"

namespace nanoteleop::session {
namespace {

constexpr double kT = 1e-3;  // the touch's 1 kHz loop
constexpr double kOutageStart_s = 2.6;   // in the press hold of the reference touch (2.5 s … 3 s): tip in contact
constexpr double kOutage_s = 50e-3;
constexpr double kReEnable_s = 2.9;
constexpr double kQuiet_s = 0.1;

// The first tick n whose time n·T (as the session computes it) is at or after t: the tick whose send an outage
// starting at t loses first, and the tick a scripted press at t presses on.
std::uint64_t FirstTickAtOrAfter(double t) {
  std::uint64_t n = 0;
  while (static_cast<double>(n) * kT < t - 1e-9 * kT) ++n;
  return n;
}

SessionParams OutageParams(bool safety) {
  SessionParams params = MakeTouchSessionParams();
  params.link.command.outages = {{kOutageStart_s, kOutage_s}};
  params.link.feedback.outages = {{kOutageStart_s, kOutage_s}};
  params.safety.enabled = safety;
  params.safety.rejoin_quiet_time = kQuiet_s;
  params.safety.re_enable_at = {kReEnable_s};
  return params;
}

// A session and every sample of its first `ticks` ticks.
struct Recorded {
  std::unique_ptr<std::vector<SessionSample>> samples = std::make_unique<std::vector<SessionSample>>();
  std::unique_ptr<Session> session;
};

Recorded Record(const SessionParams& params, std::uint64_t ticks = 3500) {
  Recorded r;
  r.samples->reserve(ticks);
  std::vector<SessionSample>* samples = r.samples.get();
  r.session = std::make_unique<Session>(params, nullptr, [samples](const SessionSample& s) { samples->push_back(s); });
  r.session->Run(ticks);
  return r;
}

bool Holding(const SessionSample& s) { return (s.slave_flags & teleop::kSlaveSafeHold) != 0u; }
teleop::MasterSafetyMode Mode(const SessionSample& s) { return static_cast<teleop::MasterSafetyMode>(s.safety_master_mode); }

// A scripted emergency stop and re-enable (safety.emergency_stop_at, re_enable_at: what a live session records,
// docs/live.md) press exactly what MasterSide::EmergencyStop and RequestReEnable press before the same ticks, and a
// steered intention equal to the script changes nothing: the samples are bit-identical, and the stop zeroes the
// force from its tick until the rejoin.
TEST(SessionScriptedPressesTest, ScriptedStopsAndReEnablesEqualLivePresses) {
  constexpr double kStop_s = 2.6;
  constexpr double kAgain_s = 2.8;
  SessionParams scripted = MakeTouchSessionParams();
  scripted.safety.enabled = true;
  scripted.safety.rejoin_quiet_time = kQuiet_s;
  SessionParams live = scripted;
  scripted.safety.emergency_stop_at = {kStop_s};
  scripted.safety.re_enable_at = {kAgain_s};
  const Recorded a = Record(scripted);
  Session b(live);
  const std::uint64_t stop = FirstTickAtOrAfter(kStop_s);
  const std::uint64_t again = FirstTickAtOrAfter(kAgain_s);
  for (std::uint64_t n = 0; n < a.samples->size(); ++n) {
    if (n == stop) b.mutable_master().EmergencyStop();
    if (n == again) b.mutable_master().RequestReEnable();
    b.mutable_master().SteerIntention(live.intention.Sample(static_cast<double>(n) * kT));
    const SessionSample& s = b.Step();
    const SessionSample& expected = (*a.samples)[n];
    ASSERT_EQ(s.f_H_M, expected.f_H_M) << n;
    ASSERT_EQ(s.p_MH, expected.p_MH) << n;
    ASSERT_EQ(s.p_ST, expected.p_ST) << n;
    ASSERT_EQ(s.safety_master_mode, expected.safety_master_mode) << n;
    if (n >= stop && Mode(s) != teleop::MasterSafetyMode::kEngaged) {
      ASSERT_EQ(s.f_H_M, (std::array<double, 3>{0.0, 0.0, 0.0})) << n;
    }
  }
  EXPECT_EQ(Mode((*a.samples)[stop]), teleop::MasterSafetyMode::kSafeStop);
  EXPECT_NE(Mode((*a.samples)[stop - 1]), teleop::MasterSafetyMode::kSafeStop);
  EXPECT_EQ(Mode((*a.samples)[again]), teleop::MasterSafetyMode::kRejoining);
  EXPECT_EQ(Mode(a.samples->back()), teleop::MasterSafetyMode::kEngaged);
  EXPECT_EQ(a.session->master().safety_state().emergency_stops, 1u);
}

// A 50 ms outage of both directions in the press hold, re-enable scripted at 2.9 s, quiet time 0.1 s. Every tick
// time below is derived from the rules (docs/safety.md), not measured: with L the first tick whose send the outage
// loses, the master's last feedback arrives on tick L (the slave's of tick L − 1), the slave's last command on tick
// L − 1; N = 10 periods later the slave holds (tick L + 9) and the master stops (tick L + 10).
TEST(SessionSafetyTest, AnOutageStopsBothSidesAndForceReturnsOnlyThroughReEnableAndQuietTime) {
  const Recorded without = Record(OutageParams(false));
  const Recorded with = Record(OutageParams(true));
  const std::vector<SessionSample>& off = *without.samples;
  const std::vector<SessionSample>& on = *with.samples;
  const Session* session = with.session.get();
  const std::uint64_t L = FirstTickAtOrAfter(kOutageStart_s);
  const std::uint64_t back = FirstTickAtOrAfter(kOutageStart_s + kOutage_s);  // first send delivered again
  const std::uint64_t R = FirstTickAtOrAfter(kReEnable_s);
  const std::uint64_t quiet_ticks = 100;  // 0.1 s at 1 kHz
  ASSERT_GT(on.size(), R + quiet_ticks + 50);

  // Until the slave's declaration the run is the run without safety, bit for bit.
  for (std::uint64_t n = 0; n < L + 9; ++n) {
    ASSERT_EQ(on[n].f_H_M, off[n].f_H_M) << n;
    ASSERT_EQ(on[n].p_ST_reference, off[n].p_ST_reference) << n;
    ASSERT_EQ(Mode(on[n]), teleop::MasterSafetyMode::kEngaged) << n;
  }
  // The tip is in contact and the hand feels the press when the link goes.
  EXPECT_TRUE(on[L].in_contact);
  EXPECT_GT(std::abs(on[L + 9].f_H_M[2]), 0.1);

  // The master: lost declared on tick L + 10, its force 0 on that very tick (0 ms ≤ 2 ms after the declaration).
  EXPECT_EQ(static_cast<teleop::LinkState>(on[L + 9].safety_feedback_link), teleop::LinkState::kLinked);
  EXPECT_EQ(static_cast<teleop::LinkState>(on[L + 10].safety_feedback_link), teleop::LinkState::kLost);
  EXPECT_EQ(Mode(on[L + 10]), teleop::MasterSafetyMode::kSafeStop);
  // No force from the declaration until the quiet time after the re-enable is over, though the link is back.
  for (std::uint64_t n = L + 10; n < R + quiet_ticks; ++n) {
    ASSERT_EQ(on[n].f_H_M, (std::array<double, 3>{0.0, 0.0, 0.0})) << n;
    ASSERT_NE(Mode(on[n]), teleop::MasterSafetyMode::kEngaged) << n;
  }
  EXPECT_EQ(static_cast<teleop::LinkState>(on[back + 2].safety_feedback_link), teleop::LinkState::kLinked);
  EXPECT_EQ(Mode(on[R - 1]), teleop::MasterSafetyMode::kSafeStop);
  EXPECT_EQ(Mode(on[R]), teleop::MasterSafetyMode::kRejoining);
  EXPECT_EQ(Mode(on[R + quiet_ticks]), teleop::MasterSafetyMode::kEngaged);  // every rejoining tick was quiet

  // The slave: holds from tick L + 9 (its command watchdog), x, y at the stage position of the tick's start, z
  // ramped at v_r·T per tick to exactly D, then held, until the rejoin command of tick R releases it.
  const double D = OutageParams(true).safety.retract_distance;
  const double v = OutageParams(true).safety.retract_speed;
  const std::array<double, 3> origin = on[L + 8].p_ST;
  EXPECT_FALSE(Holding(on[L + 8]));
  for (std::uint64_t n = L + 9; n < R; ++n) {
    ASSERT_TRUE(Holding(on[n])) << n;
    const double k = static_cast<double>(n - (L + 9) + 1);
    ASSERT_EQ(on[n].p_ST_reference[0], origin[0]) << n;
    ASSERT_EQ(on[n].p_ST_reference[1], origin[1]) << n;
    // Tolerance: the ramp is origin + min(v·k·T, D), rounded once in the sum (ulps of 5 nm + D, 1e-23 m).
    ASSERT_NEAR(on[n].p_ST_reference[2] - origin[2], std::min(v * k * kT, D), 1e-21) << n;
  }
  EXPECT_EQ(on[R - 1].p_ST_reference[2], origin[2] + D);  // D/v = 0.2 s < R − L − 9 ticks: fully retracted
  EXPECT_FALSE(on[R - 1].in_contact);                      // 200 nm released the tip from the press
  EXPECT_FALSE(Holding(on[R]));

  // No jump when the slave follows again and when force returns: the command continues from where the slave is
  // (re-anchored), not from where it was before the outage (D = 200 nm lower). Bound: 1 nm per tick, the hand's
  // own motion at α_p = 1e-6 (z) … 1e-5 (x, y) and ≤ 0.1 m/s is ≤ 1 nm per tick.
  for (std::uint64_t n = R - 1; n < R + quiet_ticks + 20; ++n) {
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_LT(std::abs(on[n + 1].p_ST_reference[axis] - on[n].p_ST_reference[axis]), 1e-9) << n << " " << axis;
    }
  }
  // Force returns, small (the quiet rule's threshold at the first engaged tick).
  EXPECT_LT(std::hypot(on[R + quiet_ticks].f_H_M[0], on[R + quiet_ticks].f_H_M[1], on[R + quiet_ticks].f_H_M[2]),
            0.05 + 1e-3);

  const teleop::MasterSafetyState& gate = session->master().safety_state();
  EXPECT_EQ(gate.trips, 1u);
  EXPECT_EQ(gate.re_enables, 1u);
  EXPECT_EQ(gate.rejoins, 1u);
  EXPECT_EQ(session->master().watchdog_state().losses, 1u);
  EXPECT_EQ(session->slave().hold_state().holds, 1u);
  EXPECT_EQ(session->slave().hold_state().resumes, 1u);
}

// A re-enable while the link is still lost is refused; the next one (link back) is accepted.
TEST(SessionSafetyTest, AReEnableDuringTheOutageIsRefused) {
  SessionParams params = OutageParams(true);
  params.safety.re_enable_at = {kOutageStart_s + 0.03, kReEnable_s};
  const Recorded r = Record(params);
  const Session* session = r.session.get();
  EXPECT_EQ(session->master().safety_state().refused_re_enables, 1u);
  EXPECT_EQ(session->master().safety_state().re_enables, 1u);
}

// With the safety on and no outage nothing changes: the loop is the one without it, bit for bit.
TEST(SessionSafetyTest, WithoutAFaultTheSafetyChangesNothing) {
  SessionParams on = MakeTouchSessionParams();
  on.safety.enabled = true;
  const Recorded without = Record(MakeTouchSessionParams(), 0);
  const Recorded with = Record(on, 0);
  const std::vector<SessionSample>& a = *without.samples;
  const std::vector<SessionSample>& b = *with.samples;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t n = 0; n < a.size(); ++n) {
    ASSERT_EQ(a[n].f_H_M, b[n].f_H_M) << n;
    ASSERT_EQ(a[n].p_ST, b[n].p_ST) << n;
    ASSERT_EQ(b[n].safety_master_mode, 0) << n;
  }
}

// The master side alone on a link whose slave end the test drives: a restarted slave (new incarnation), the
// operator's RequestReEnable and EmergencyStop, and NotePeerFrame.
class MasterSideSafetyTest : public ::testing::Test {
 protected:
  MasterSideSafetyTest() : link_(teleop::InProcessLinkParams{}) {
    params_ = MakeTouchSessionParams();
    params_.safety.enabled = true;
    params_.safety.rejoin_quiet_time = 0.0;
    params_.safety.rejoin_force = 10.0;  // any force is quiet: the tests watch the transitions
    master_ = std::make_unique<MasterSide>(params_, MakeSessionMasterDevice(params_), &link_.master_side(),
                                           teleop::SlaveFeedback{});
  }
  // One master tick, after a feedback of `sequence` and `incarnation` (none if sequence is 0).
  teleop::MasterSafetyMode Tick(std::uint64_t sequence, std::uint64_t incarnation) {
    if (sequence > 0) {
      teleop::SlaveFeedback feedback;
      feedback.sequence = sequence;
      feedback.incarnation = incarnation;
      link_.slave_side().SendFeedback(feedback);
    }
    master_->Tick();
    teleop::MasterCommand command;
    if (link_.slave_side().ReceiveLatestCommand(&command)) last_flags_ = command.flags;
    return master_->safety_state().mode;
  }
  SessionParams params_;
  teleop::InProcessLink link_;
  std::unique_ptr<MasterSide> master_;
  std::uint32_t last_flags_ = 0;
};

TEST_F(MasterSideSafetyTest, ARestartedSlaveRejoinsOnlyThroughReEnable) {
  for (std::uint64_t n = 1; n <= 20; ++n) ASSERT_EQ(Tick(n, 5), teleop::MasterSafetyMode::kEngaged);
  EXPECT_EQ(Tick(1, 6), teleop::MasterSafetyMode::kSafeStop);  // the slave started again
  EXPECT_NE(last_flags_ & teleop::kMasterSafeStop, 0u);
  EXPECT_EQ(master_->watchdog_state().restarts, 1u);
  for (std::uint64_t n = 2; n <= 20; ++n) ASSERT_EQ(Tick(n, 6), teleop::MasterSafetyMode::kSafeStop);
  master_->RequestReEnable();
  EXPECT_EQ(Tick(21, 6), teleop::MasterSafetyMode::kRejoining);
  EXPECT_NE(last_flags_ & teleop::kMasterRejoin, 0u);
  EXPECT_EQ(Tick(22, 6), teleop::MasterSafetyMode::kEngaged);  // quiet time 0: the first quiet tick
  EXPECT_EQ(last_flags_ & (teleop::kMasterRejoin | teleop::kMasterSafeStop), 0u);
}

TEST_F(MasterSideSafetyTest, EmergencyStopLatchesAndNotedFramesFeedTheWatchdog) {
  for (std::uint64_t n = 1; n <= 5; ++n) Tick(n, 5);
  master_->EmergencyStop();
  EXPECT_EQ(Tick(6, 5), teleop::MasterSafetyMode::kSafeStop);
  EXPECT_EQ(master_->f_A_M(), Eigen::Vector3d::Zero());
  // Frames noted from outside keep the link up without any feedback through the transport.
  for (std::uint64_t n = 7; n <= 40; ++n) {
    master_->NotePeerFrame(n, 5);
    ASSERT_EQ(Tick(0, 0), teleop::MasterSafetyMode::kSafeStop);
  }
  EXPECT_EQ(master_->watchdog_state().state, teleop::LinkState::kLinked);
  master_->RequestReEnable();
  master_->NotePeerFrame(41, 5);
  EXPECT_EQ(Tick(0, 0), teleop::MasterSafetyMode::kRejoining);
  EXPECT_FALSE(master_->safety_state().emergency_latched);
  // Without frames the link goes after 10 ticks and a re-enable is refused.
  for (int k = 0; k < 10; ++k) Tick(0, 0);
  EXPECT_EQ(master_->watchdog_state().state, teleop::LinkState::kLost);
  master_->RequestReEnable();
  EXPECT_EQ(Tick(0, 0), teleop::MasterSafetyMode::kSafeStop);
  EXPECT_EQ(master_->safety_state().refused_re_enables, 1u);
}

}  // namespace
}  // namespace nanoteleop::session
