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

}  // namespace
}  // namespace nanoteleop::live
