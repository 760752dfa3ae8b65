#include "live/dashboard.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "teleop/master_safety.h"

namespace nanoteleop::live {
namespace {

LiveFrame Frame() {
  LiveFrame frame;
  frame.sample.time_s = 12.5;
  frame.sample.gap_m = 3.25e-9;
  frame.sample.f_T_S[2] = -1.5e-9;
  frame.sample.f_H_M[2] = -0.15;
  frame.sample.p_MH = {1e-3, -2e-3, 4.5e-3};
  frame.sample.p_ST = {1e-9, -2e-9, 0.0};
  frame.sample.energy_observed_J[2] = 2.5e-6;
  frame.p_intent_M = {1e-3, -2e-3, 4.25e-3};
  frame.force_scale = 1e8;
  frame.position_scale = 1e-6;
  frame.contact = ContactState::kAttractive;
  frame.timing.period_s = 1e-3;
  frame.timing.ticks = 12500;
  frame.timing.overruns = 3;
  frame.timing.deadline_misses = 2;
  frame.timing.max_lateness_s = 0.75e-3;
  frame.timing.last_tick_work_s = 12e-6;
  return frame;
}

std::string Text(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

TEST(DashboardTest, FitsAPlain80By24Terminal) {
  DashboardHistory history;
  for (int i = 0; i < 100; ++i) history.Add(Frame());
  LiveFrame frame = Frame();
  frame.emergency_stop = true;
  frame.dead_man_released = true;
  frame.renders_force = false;
  frame.pressing = true;
  frame.timing.ticks = 123456789012345ull;  // wide numbers are cut, never wrapped
  const std::vector<std::string> lines = RenderDashboard(frame, history);
  ASSERT_EQ(lines.size(), 24u);
  for (const std::string& line : lines) {
    EXPECT_LE(line.size(), 80u) << line;
    for (const char c : line) EXPECT_TRUE(c >= 32 && c < 127) << "not printable ASCII in: " << line;
  }
}

TEST(DashboardTest, ShowsTheValuesWithTheirUnits) {
  const std::string text = Text(RenderDashboard(Frame(), DashboardHistory{}));
  EXPECT_NE(text.find("gap               3.250 nm"), std::string::npos) << text;
  EXPECT_NE(text.find("tip force        -1.500 nN"), std::string::npos) << text;
  EXPECT_NE(text.find("felt force      -0.1500 N"), std::string::npos) << text;
  EXPECT_NE(text.find("hand z            4.500 mm      intended z        4.250 mm"), std::string::npos) << text;
  EXPECT_NE(text.find("hand x, y       1.000   -2.000 mm   stage x, y    1.000   -2.000 nm"), std::string::npos)
      << text;
  EXPECT_NE(text.find("energy obs    2.500e-06 J"), std::string::npos) << text;
  EXPECT_NE(text.find("a_p 1e-06 m/m  a_f 1e+08 N/N"), std::string::npos) << text;
  EXPECT_NE(text.find("loop   1000 Hz  ticks 12500  overruns 3  misses 2  worst late 0.750 ms"), std::string::npos)
      << text;
  EXPECT_NE(text.find("work 12.0 us"), std::string::npos) << text;
  EXPECT_NE(text.find("link         up"), std::string::npos) << text;
  EXPECT_NE(text.find("safety       engaged"), std::string::npos) << text;
  EXPECT_EQ(text.find("EMERGENCY STOP:"), std::string::npos);
  EXPECT_EQ(text.find("DEAD-MAN RELEASED"), std::string::npos);
}

TEST(DashboardTest, NamesEveryContactState) {
  for (const auto& [state, name] : {std::pair{ContactState::kFree, "FREE"},
                                    std::pair{ContactState::kAttractive, "ATTRACTIVE"},
                                    std::pair{ContactState::kContact, "CONTACT"},
                                    std::pair{ContactState::kJumped, "JUMPED"}}) {
    LiveFrame frame = Frame();
    frame.contact = state;
    const std::string text = Text(RenderDashboard(frame, DashboardHistory{}));
    EXPECT_NE(text.find(std::string("contact      ") + name + "\n"), std::string::npos) << text;
  }
}

TEST(DashboardTest, ShowsTheEmergencyStopTheDeadManTheClutchAndALostLink) {
  LiveFrame frame = Frame();
  frame.emergency_stop = true;
  frame.dead_man_released = true;
  frame.link_up = false;
  frame.clutch_open = true;
  frame.sample.safety_master_mode = static_cast<std::int32_t>(teleop::MasterSafetyMode::kSafeStop);
  const std::string text = Text(RenderDashboard(frame, DashboardHistory{}));
  EXPECT_NE(text.find("safety       safe_stop  CLUTCH OPEN"), std::string::npos) << text;
  EXPECT_NE(text.find("i clutch (indexing)"), std::string::npos) << text;
  EXPECT_NE(RenderLogLine(frame).find(" CLUTCH "), std::string::npos) << RenderLogLine(frame);
  EXPECT_NE(text.find("*** EMERGENCY STOP: no force. x clears (then the safe start) ***"), std::string::npos) << text;
  EXPECT_NE(text.find("*** DEAD-MAN RELEASED"), std::string::npos) << text;
  EXPECT_NE(text.find("link         DOWN"), std::string::npos) << text;
  EXPECT_NE(text.find("safety       safe_stop"), std::string::npos) << text;
}

TEST(DashboardTest, TheHistoryIsTheLastRefreshesOldestFirst) {
  DashboardHistory history;
  for (int i = 0; i < 70; ++i) {
    LiveFrame frame;
    frame.sample.f_T_S[2] = i;
    history.Add(frame);
  }
  const std::vector<double> values = history.tip_force_z_N();
  ASSERT_EQ(values.size(), DashboardHistory::kLength);
  EXPECT_EQ(values.front(), 10.0);
  EXPECT_EQ(values.back(), 69.0);
  const std::string text = Text(RenderDashboard(Frame(), history));
  EXPECT_NE(text.find("[ "), std::string::npos);   // the lowest at the start
  EXPECT_NE(text.find("#]"), std::string::npos);   // the highest at the end
}

TEST(DashboardTest, TheLogLineSaysTheEssentials) {
  LiveFrame frame = Frame();
  frame.emergency_stop = true;
  EXPECT_EQ(RenderLogLine(frame),
            "t 12.500 s gap 3.250 nm tip -1.500 nN felt -0.1500 N attractive safety engaged E-STOP overruns 3 "
            "misses 2");
}

}  // namespace
}  // namespace nanoteleop::live
