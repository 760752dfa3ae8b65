#include "live/live_frame.h"

#include <gtest/gtest.h>

#include "live/latest_value.h"

namespace nanoteleop::live {
namespace {

TEST(LiveFrameTest, TravelsWholeThroughALatestValue) {
  LatestValue<LiveFrame> value;
  LiveFrame frame;
  frame.sample.gap_m = 3.5e-9;
  frame.contact = ContactState::kAttractive;
  frame.emergency_stop = true;
  value.Store(frame);
  const LiveFrame loaded = value.Load();
  EXPECT_EQ(loaded.sample.gap_m, 3.5e-9);
  EXPECT_EQ(loaded.contact, ContactState::kAttractive);
  EXPECT_TRUE(loaded.emergency_stop);
}

TEST(LiveFrameTest, ContactStatesFollowTheContactAndTheAttraction) {
  session::SessionSample s;
  s.f_T_S[2] = -0.5 * kAttractionThreshold_N;  // a pull below the threshold: free
  EXPECT_EQ(ClassifyContact(s, 0.0), ContactState::kFree);
  s.f_T_S[2] = -2e-12;
  EXPECT_EQ(ClassifyContact(s, 0.0), ContactState::kAttractive);
  s.f_T_S[2] = 1e-12;  // repulsive but not in contact (a noisy read-out): free
  EXPECT_EQ(ClassifyContact(s, 0.0), ContactState::kFree);
  s.in_contact = true;
  s.f_T_S[2] = -5e-9;  // adhesion in contact is contact, not attraction
  EXPECT_EQ(ClassifyContact(s, 0.1), ContactState::kJumped);
  EXPECT_EQ(ClassifyContact(s, kJumpShown_s), ContactState::kContact);
  s.in_contact = false;
  s.neck_formed = true;
  EXPECT_EQ(ClassifyContact(s, 1.0), ContactState::kContact);
  EXPECT_EQ(ContactStateName(ContactState::kFree), "free");
  EXPECT_EQ(ContactStateName(ContactState::kAttractive), "attractive");
  EXPECT_EQ(ContactStateName(ContactState::kContact), "contact");
  EXPECT_EQ(ContactStateName(ContactState::kJumped), "jumped");
}

}  // namespace
}  // namespace nanoteleop::live
