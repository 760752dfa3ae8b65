#include "live/live_safety.h"

#include <gtest/gtest.h>

namespace nanoteleop::live {
namespace {

using teleop::LinkState;
using teleop::MasterSafetyMode;

// A stand-in for the master's gate, as teleop/master_safety.h states it for these inputs: a stop → kSafeStop; a
// re-enable in kSafeStop with the link kLinked → kRejoining; kRejoining → kEngaged after `quiet` ticks.
struct Gate {
  MasterSafetyMode mode = MasterSafetyMode::kEngaged;
  int rejoining_ticks = 0;
  static constexpr int kQuiet = 3;
  void Apply(const LiveSafetyAction& action, LinkState link) {
    if (action.emergency_stop) {
      mode = MasterSafetyMode::kSafeStop;
    } else if (action.re_enable && mode == MasterSafetyMode::kSafeStop && link == LinkState::kLinked) {
      mode = MasterSafetyMode::kRejoining;
      rejoining_ticks = 0;
    } else if (mode == MasterSafetyMode::kRejoining && ++rejoining_ticks >= kQuiet) {
      mode = MasterSafetyMode::kEngaged;
    }
  }
};

struct Harness {
  LiveSafetyState state;
  Gate gate;
  LinkState link = LinkState::kLinked;
  bool dead_man = true;
  bool device_ok = true;
  LiveSafetyAction Tick(bool stop = false, bool clear = false) {
    LiveSafetyInput input;
    input.emergency_stop_pressed = stop;
    input.clear_pressed = clear;
    input.dead_man_held = dead_man;
    input.device_ok = device_ok;
    input.gate_mode = gate.mode;
    input.link = link;
    const LiveSafetyAction action = UpdateLiveSafety(input, &state);
    EXPECT_FALSE(action.emergency_stop && action.re_enable);
    gate.Apply(action, link);
    return action;
  }
  void TickUntilEngaged() {
    for (int n = 0; n < 10 && gate.mode != MasterSafetyMode::kEngaged; ++n) Tick();
    ASSERT_EQ(gate.mode, MasterSafetyMode::kEngaged);
  }
};

TEST(LiveSafetyTest, SafeStartStopsOnTheFirstTickThenReEnablesOnce) {
  Harness h;
  const LiveSafetyAction first = h.Tick();
  EXPECT_TRUE(first.emergency_stop);
  EXPECT_EQ(h.gate.mode, MasterSafetyMode::kSafeStop);
  const LiveSafetyAction second = h.Tick();
  EXPECT_TRUE(second.re_enable);
  EXPECT_EQ(h.gate.mode, MasterSafetyMode::kRejoining);
  h.TickUntilEngaged();
  EXPECT_EQ(h.state.stop_requests, 1u);
  EXPECT_EQ(h.state.re_enable_requests, 1u);
}

TEST(LiveSafetyTest, SafeStartWaitsForTheLink) {
  Harness h;
  h.link = LinkState::kWaitingForPeer;
  h.Tick();
  for (int n = 0; n < 5; ++n) EXPECT_FALSE(h.Tick().re_enable);
  h.link = LinkState::kLinked;
  EXPECT_TRUE(h.Tick().re_enable);
}

TEST(LiveSafetyTest, EmergencyStopLatchesUntilCleared) {
  Harness h;
  h.Tick();
  h.TickUntilEngaged();
  EXPECT_TRUE(h.Tick(/*stop=*/true).emergency_stop);
  EXPECT_EQ(h.gate.mode, MasterSafetyMode::kSafeStop);
  EXPECT_TRUE(h.state.latched);
  // Nothing but the clear key brings force back: not time, not the dead-man.
  for (int n = 0; n < 20; ++n) EXPECT_FALSE(h.Tick().re_enable);
  h.dead_man = false;
  h.Tick();
  h.dead_man = true;
  for (int n = 0; n < 5; ++n) EXPECT_FALSE(h.Tick().re_enable);
  EXPECT_EQ(h.gate.mode, MasterSafetyMode::kSafeStop);
  const LiveSafetyAction cleared = h.Tick(false, /*clear=*/true);
  EXPECT_TRUE(cleared.re_enable);
  EXPECT_FALSE(h.state.latched);
  EXPECT_EQ(h.gate.mode, MasterSafetyMode::kRejoining);  // then the safe start's quiet time
  h.TickUntilEngaged();
  EXPECT_EQ(h.state.emergency_stops, 1u);
  EXPECT_EQ(h.state.clears, 1u);
}

TEST(LiveSafetyTest, EmergencyStopWhileRejoiningStopsAgain) {
  Harness h;
  h.Tick();
  h.Tick();
  ASSERT_EQ(h.gate.mode, MasterSafetyMode::kRejoining);
  EXPECT_TRUE(h.Tick(true).emergency_stop);
  EXPECT_EQ(h.gate.mode, MasterSafetyMode::kSafeStop);
}

TEST(LiveSafetyTest, DeadManReleaseStopsAndPressReEnables) {
  Harness h;
  h.Tick();
  h.TickUntilEngaged();
  h.dead_man = false;
  EXPECT_TRUE(h.Tick().emergency_stop);
  EXPECT_EQ(h.state.dead_man_releases, 1u);
  for (int n = 0; n < 5; ++n) {
    const LiveSafetyAction held = h.Tick();
    EXPECT_FALSE(held.emergency_stop);  // already stopped: one request
    EXPECT_FALSE(held.re_enable);
  }
  h.dead_man = true;
  EXPECT_TRUE(h.Tick().re_enable);
  h.TickUntilEngaged();
}

TEST(LiveSafetyTest, ALostLinkNeedsAnOperatorAction) {
  Harness h;
  h.Tick();
  h.TickUntilEngaged();
  // The gate trips on its own (the DDS watchdog): the controls do not re-enable it when the link returns.
  h.gate.mode = MasterSafetyMode::kSafeStop;
  h.link = LinkState::kLost;
  h.Tick();
  h.link = LinkState::kLinked;
  for (int n = 0; n < 10; ++n) EXPECT_FALSE(h.Tick().re_enable);
  EXPECT_TRUE(h.Tick(false, true).re_enable);  // the clear key is the operator's re-enable
}

TEST(LiveSafetyTest, AFailedDeviceStops) {
  Harness h;
  h.Tick();
  h.TickUntilEngaged();
  h.device_ok = false;
  EXPECT_TRUE(h.Tick().emergency_stop);
  EXPECT_FALSE(LiveForceWanted(h.state, LiveSafetyInput{false, false, true, false, MasterSafetyMode::kSafeStop,
                                                         LinkState::kLinked}));
}

}  // namespace
}  // namespace nanoteleop::live
