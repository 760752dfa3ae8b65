#include "teleop_dds/ros2_topics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "common/error.h"
#include "common/random.h"
#include "teleop_dds/endpoint.h"
#include "tests/teleop_dds/malloc_counter.h"

// DDS domains of these tests: 191–195, one per test that creates entities, so ctest -j2 never crosses them (the
// wire tests use 181–186). CYCLONEDDS_URI is unset by ctest: the participant runs on the embedded loopback config.

namespace nanoteleop::teleop_dds {
namespace {

void ExpectStamp(double time_s, std::int32_t sec, std::uint32_t nanosec) {
  const std::optional<Ros2Stamp> stamp = ToRos2Stamp(time_s);
  ASSERT_TRUE(stamp.has_value()) << time_s;
  EXPECT_EQ(stamp->sec, sec) << time_s;
  EXPECT_EQ(stamp->nanosec, nanosec) << time_s;
}

// Nearest nanosecond, the carry into sec, and the refusals (exact: each input's nanosecond part is decided by more
// than the double's own rounding of the product, ~1e-7 ns at these magnitudes).
TEST(Ros2TopicsTest, StampRoundsToTheNearestNanosecond) {
  ExpectStamp(0.0, 0, 0);
  ExpectStamp(-0.0, 0, 0);
  ExpectStamp(1.5, 1, 500'000'000);
  ExpectStamp(12.345678901, 12, 345'678'901);
  ExpectStamp(2.0000000004, 2, 0);
  ExpectStamp(2.0000000006, 2, 1);
  ExpectStamp(0.9999999996, 1, 0);  // rounds up to a whole second: carried
  ExpectStamp(2147483647.0, std::numeric_limits<std::int32_t>::max(), 0);
  EXPECT_FALSE(ToRos2Stamp(2147483648.0).has_value());  // sec beyond int32
  EXPECT_FALSE(ToRos2Stamp(-1e-12).has_value());
  EXPECT_FALSE(ToRos2Stamp(-1.0).has_value());
  EXPECT_FALSE(ToRos2Stamp(std::numeric_limits<double>::quiet_NaN()).has_value());
  EXPECT_FALSE(ToRos2Stamp(std::numeric_limits<double>::infinity()).has_value());
}

// stamp → s → stamp is the identity below 2^21 s (24 days): there a double resolves 2^-31 s, so sec + ns·1e-9 is
// within 0.25 ns of the exact value and rounds back to the same nanosecond.
TEST(Ros2TopicsTest, StampRoundTripsThroughSeconds) {
  common::RandomGenerator rng(14);
  for (int i = 0; i < 100000; ++i) {
    const Ros2Stamp stamp{static_cast<std::int32_t>(rng.NextU64() % (1u << 21)),
                          static_cast<std::uint32_t>(rng.NextU64() % 1'000'000'000u)};
    const double seconds = Ros2StampSeconds(stamp);
    const std::optional<Ros2Stamp> back = ToRos2Stamp(seconds);
    ASSERT_TRUE(back.has_value());
    ASSERT_EQ(back->sec, stamp.sec) << seconds;
    ASSERT_EQ(back->nanosec, stamp.nanosec) << seconds;
  }
}

TEST(Ros2TopicsTest, StreamsHaveTheirRos2TypesAndProfiles) {
  EXPECT_EQ(Ros2StreamTypeName(Ros2Stream::kTipWrench), "geometry_msgs/msg/WrenchStamped");
  EXPECT_EQ(Ros2StreamTypeName(Ros2Stream::kHandleWrench), "geometry_msgs/msg/WrenchStamped");
  EXPECT_EQ(Ros2StreamTypeName(Ros2Stream::kTipPosition), "geometry_msgs/msg/PointStamped");
  EXPECT_EQ(Ros2StreamTypeName(Ros2Stream::kTipGap), "geometry_msgs/msg/PointStamped");
  EXPECT_EQ(Ros2StreamTypeName(Ros2Stream::kDevicePose), "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(Ros2QosProfileName(Ros2StreamQos(Ros2Stream::kHandleWrench)), "default");
  for (const Ros2Stream s : {Ros2Stream::kTipWrench, Ros2Stream::kTipPosition, Ros2Stream::kTipGap,
                             Ros2Stream::kDevicePose}) {
    EXPECT_EQ(Ros2QosProfileName(Ros2StreamQos(s)), "sensor_data") << Ros2StreamName(s);
  }
}

TEST(Ros2TopicsTest, ParamsAreValidatedBeforeAnyEntity) {
  Ros2TopicParams params;
  params.domain_id = 233;
  try {
    Ros2Topics topics(params);
    ADD_FAILURE() << "domain 233 accepted";
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Ros2TopicParams.domain_id (233) must be ", 0), 0u) << e.what();
  }
  params.domain_id = 191;
  params.topics.tip_wrench = "/nanoteleop/tip-wrench";
  try {
    Ros2Topics topics(params);
    ADD_FAILURE() << "a '-' in a name accepted";
  } catch (const common::ValidationError& e) {
    EXPECT_STREQ(e.what(),
                 "Ros2TopicNames.tip_wrench (\"/nanoteleop/tip-wrench\") must hold only ASCII letters, digits, '_' "
                 "and '/'");
  }
  params.topics = {};
  params.handle_wrench_frame_id = "";
  try {
    Ros2Topics topics(params);
    ADD_FAILURE() << "an empty frame id accepted";
  } catch (const common::ValidationError& e) {
    EXPECT_STREQ(e.what(), "Ros2TopicParams.handle_wrench_frame_id (\"\") must not be empty");
  }
}

// Publishing needs no subscriber; a time without a stamp is refused and counted; nothing arrives on the device pose.
TEST(Ros2TopicsTest, PublishCountsAndRefusesTimesWithoutAStamp) {
  Ros2TopicParams params;
  params.domain_id = 192;
  Ros2Topics topics(params);
  EXPECT_TRUE(topics.PublishTipWrench(0.001, {0.0, 0.0, 1e-9}));
  EXPECT_TRUE(topics.PublishHandleWrench(0.001, {0.0, 0.0, 0.1}));
  EXPECT_TRUE(topics.PublishTipPosition(0.001, {1e-6, 2e-6, 3e-9}));
  EXPECT_TRUE(topics.PublishTipGap(0.001, 2e-10));
  EXPECT_FALSE(topics.PublishTipWrench(-0.001, {0.0, 0.0, 1e-9}));
  EXPECT_FALSE(topics.PublishTipGap(std::numeric_limits<double>::quiet_NaN(), 2e-10));
  EXPECT_EQ(topics.counters().published, 4u);
  EXPECT_EQ(topics.counters().refused, 2u);
  Ros2DevicePose pose{7.0, {1.0, 2.0, 3.0}};
  EXPECT_FALSE(topics.TakeDevicePose(&pose));
  EXPECT_EQ(pose.stamp_s, 7.0);  // untouched
  EXPECT_EQ(topics.counters().poses_taken, 0u);
  EXPECT_EQ(topics.MatchedPeers(Ros2Stream::kTipWrench), 0);
  EXPECT_EQ(topics.MatchedPeers(Ros2Stream::kDevicePose), 0);
}

// Fails when CYCLONEDDS_URI reached the test (tests/teleop_dds/CMakeLists.txt unsets it).
TEST(Ros2TopicsTest, UsesTheEmbeddedLoopbackConfiguration) {
  Ros2TopicParams params;
  params.domain_id = 194;
  const Ros2Topics topics(params);
  EXPECT_EQ(topics.config_source(), ConfigSource::kEmbeddedLoopback);
}

// The ROS 2 side and an endpoint of one process share the domain: whichever goes first, the other keeps working
// (a domain deleted by the first would take the other's participant with it).
TEST(Ros2TopicsTest, SharesTheProcessDomainWithAnEndpoint) {
  DdsParams dds;
  dds.domain_id = 195;
  dds.partition = "ros2-topics-test";
  Ros2TopicParams params;
  params.domain_id = 195;
  auto topics = std::make_unique<Ros2Topics>(params);
  {
    const MasterEndpoint master(dds);
    EXPECT_EQ(master.config_source(), ConfigSource::kEmbeddedLoopback);
    EXPECT_TRUE(topics->PublishTipGap(0.0, 1e-9));
  }
  EXPECT_TRUE(topics->PublishTipGap(0.001, 1e-9));  // the endpoint gone, the domain stays
  EXPECT_EQ(topics->MatchedPeers(Ros2Stream::kTipGap), 0);
  auto master = std::make_unique<MasterEndpoint>(dds);
  EXPECT_EQ(master->config_source(), ConfigSource::kEmbeddedLoopback);  // joined the ROS 2 side's domain
  topics.reset();
  CommandFrame frame{};
  EXPECT_TRUE(master->Publish(frame));  // the ROS 2 side gone, the endpoint's participant stays
}

// The tick path allocates nothing, Cyclone's write included (each writer holds its registered instance).
TEST(Ros2TopicsTest, PublishAndTakeDoNotAllocate) {
  Ros2TopicParams params;
  params.domain_id = 193;
  Ros2Topics topics(params);
  Ros2DevicePose pose;
  const auto tick = [&](int n) {
    const double t = n * 1e-3;
    topics.PublishTipWrench(t, {0.0, 0.0, 1e-9 * n});
    topics.PublishHandleWrench(t, {0.0, 0.0, 0.1});
    topics.PublishTipPosition(t, {0.0, 0.0, 1e-9});
    topics.PublishTipGap(t, 1e-9);
    topics.TakeDevicePose(&pose);
  };
  tick(0);  // start: the first take allocates the reader's loan buffer
  testing::t_count_mallocs = true;
  for (int n = 1; n <= 1000; ++n) tick(n);
  testing::t_count_mallocs = false;
  EXPECT_EQ(testing::t_mallocs, 0);
  EXPECT_EQ(topics.counters().published, 4004u);
}

}  // namespace
}  // namespace nanoteleop::teleop_dds
