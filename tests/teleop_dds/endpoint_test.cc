#include "teleop_dds/endpoint.h"

#include <gtest/gtest.h>

#include "tests/scaling/allocation_counter.h"  // replaces the global allocation functions in this binary

#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>

#include "common/error.h"
#include "common/random.h"
#include "tests/teleop_dds/dds_test_support.h"

namespace nanoteleop::teleop_dds {
namespace {

using testing::BitIdentical;
using testing::ConnectedPair;
using testing::DoubleStream;
using testing::Handshake;
using testing::TestParams;

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Fails when CYCLONEDDS_URI reached the test (tests/teleop_dds/CMakeLists.txt unsets it): the tests must use the
// shipped loopback-only configuration.
TEST(EndpointTest, UsesTheEmbeddedLoopbackConfiguration) {
  const MasterEndpoint master(TestParams());
  EXPECT_EQ(master.config_source(), ConfigSource::kEmbeddedLoopback);
  EXPECT_EQ(master.role(), Role::kMaster);
  EXPECT_NE(master.incarnation(), 0u);
  // A second endpoint of the process joins the domain the first created.
  const SlaveEndpoint slave(TestParams());
  EXPECT_EQ(slave.config_source(), ConfigSource::kEmbeddedLoopback);
  EXPECT_NE(slave.incarnation(), master.incarnation());
}

TEST(EndpointTest, InvalidParamsAreRefusedAtConstruction) {
  DdsParams params = TestParams();
  params.domain_id = 233;
  EXPECT_THROW(MasterEndpoint{params}, common::ValidationError);
}

// Lock step: 2000 alternating frames whose doubles cover signed zeros, subnormals, 1e-300, infinities, NaN and
// random bit patterns arrive in order, none lost, bit for bit (memcmp of the converted C++ frames).
TEST(EndpointTest, LockstepFramesArriveBitIdenticalInOrder) {
  ConnectedPair link;
  auto& [master, slave] = link;
  DoubleStream values(2026);
  constexpr std::uint64_t kFrames = 2000;
  for (std::uint64_t tick = 0; tick < kFrames; ++tick) {
    CommandFrame command = testing::MakeCommandFrame(values, tick);
    ASSERT_TRUE(master.Publish(command));
    CommandFrame command_received;
    ASSERT_EQ(slave.WaitFrame(tick, 2.0, &command_received), WaitStatus::kReceived) << tick;
    EXPECT_EQ(command_received.incarnation, master.incarnation());
    EXPECT_GT(command_received.source_timestamp_ns, 0);
    command.incarnation = command_received.incarnation;  // Publish sets these two
    command.source_timestamp_ns = command_received.source_timestamp_ns;
    ASSERT_TRUE(BitIdentical(command, command_received)) << tick;

    FeedbackFrame feedback = testing::MakeFeedbackFrame(values, tick);
    ASSERT_TRUE(slave.Publish(feedback));
    FeedbackFrame feedback_received;
    ASSERT_EQ(master.WaitFrame(tick, 2.0, &feedback_received), WaitStatus::kReceived) << tick;
    EXPECT_EQ(feedback_received.incarnation, slave.incarnation());
    feedback.incarnation = feedback_received.incarnation;
    feedback.source_timestamp_ns = feedback_received.source_timestamp_ns;
    ASSERT_TRUE(BitIdentical(feedback, feedback_received)) << tick;
  }
  EXPECT_EQ(master.counters().frames_sent, kFrames);
  EXPECT_EQ(master.counters().frames_received, kFrames);
  EXPECT_EQ(slave.counters().frames_received, kFrames);
  EXPECT_EQ(slave.counters().frames_stale, 0u);
  EXPECT_EQ(master.counters().publish_failures, 0u);
}

// The per-tick calls allocate nothing after start (C++ allocations of either thread, counted by operator new).
TEST(EndpointTest, LockstepTicksDoNotAllocate) {
  ConnectedPair link;
  auto& [master, slave] = link;
  CommandFrame command{};
  CommandFrame command_received;
  FeedbackFrame feedback{};
  FeedbackFrame feedback_received;
  const long before = nanoteleop::testing::g_allocation_count.load();
  for (std::uint64_t tick = 0; tick < 200; ++tick) {
    command.tick = tick;
    feedback.tick = tick;
    ASSERT_TRUE(master.Publish(command));
    ASSERT_EQ(slave.WaitFrame(tick, 2.0, &command_received), WaitStatus::kReceived);
    ASSERT_TRUE(slave.Publish(feedback));
    ASSERT_EQ(master.WaitFrame(tick, 2.0, &feedback_received), WaitStatus::kReceived);
    EXPECT_EQ(master.TakeNewest(&feedback_received), WaitStatus::kNothingNew);
  }
  EXPECT_EQ(nanoteleop::testing::g_allocation_count.load() - before, 0);
}

// WaitFrame drops an older tick and reports a later one.
TEST(EndpointTest, LockstepWaitDropsOlderTicksAndReportsLaterOnes) {
  ConnectedPair link;
  auto& [master, slave] = link;
  CommandFrame frame{};
  CommandFrame received;
  frame.tick = 4;
  ASSERT_TRUE(master.Publish(frame));
  EXPECT_EQ(slave.WaitFrame(5, 0.2, &received), WaitStatus::kTimeout);
  EXPECT_EQ(slave.counters().frames_stale, 1u);
  frame.tick = 7;
  ASSERT_TRUE(master.Publish(frame));
  EXPECT_EQ(slave.WaitFrame(5, 2.0, &received), WaitStatus::kUnexpectedTick);
  EXPECT_EQ(received.tick, 7u);
}

// Real time: the reader gets the newest frame only (KEEP_LAST 1), once.
TEST(EndpointTest, RealtimeTakesTheNewestFrame) {
  ConnectedPair link(DdsParams::Clock::kRealtime);
  auto& [master, slave] = link;
  CommandFrame frame{};
  for (std::uint64_t tick = 1; tick <= 50; ++tick) {
    frame.tick = tick;
    ASSERT_TRUE(master.Publish(frame));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CommandFrame received;
  ASSERT_EQ(slave.TakeNewest(&received), WaitStatus::kReceived);
  EXPECT_EQ(received.tick, 50u);
  EXPECT_EQ(slave.TakeNewest(&received), WaitStatus::kNothingNew);
  // An older frame (a late duplicate) is never returned after a newer one.
  frame.tick = 20;
  ASSERT_TRUE(master.Publish(frame));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(slave.TakeNewest(&received), WaitStatus::kNothingNew);
  EXPECT_EQ(received.tick, 50u);
  EXPECT_EQ(slave.counters().frames_stale, 1u);
}

// Real time: the listener has the frame before the tick thread asks for it; its receipt time lies between the
// publish and the take (CLOCK_MONOTONIC, the clock TakeNewest documents).
TEST(EndpointTest, RealtimeFramesCarryTheirReceiptTime) {
  ConnectedPair link(DdsParams::Clock::kRealtime);
  auto& [master, slave] = link;
  timespec now{};
  const auto monotonic_ns = [&] {
    clock_gettime(CLOCK_MONOTONIC, &now);
    return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
  };
  CommandFrame frame{};
  frame.tick = 7;
  const std::int64_t sent_ns = monotonic_ns();
  ASSERT_TRUE(master.Publish(frame));
  CommandFrame received;
  std::int64_t receipt_ns = 0;
  const Clock::time_point start = Clock::now();
  WaitStatus status = WaitStatus::kNothingNew;
  while ((status = slave.TakeNewest(&received, &receipt_ns)) == WaitStatus::kNothingNew && SecondsSince(start) < 2.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::int64_t taken_ns = monotonic_ns();
  ASSERT_EQ(status, WaitStatus::kReceived);
  EXPECT_EQ(received.tick, 7u);
  EXPECT_GE(receipt_ns, sent_ns);
  EXPECT_LE(receipt_ns, taken_ns);
}

// Real time: a receive hook answers each command as it is delivered (the round-trip benchmark's echo; within one
// process Cyclone delivers on the publishing thread, from another on its receive thread), and the master's
// WaitFrame, woken by its listener, gets every answer of 200 commands in order; removed, it answers no more.
TEST(EndpointTest, RealtimeReceiveHookAnswersOnTheReceiveThread) {
  ConnectedPair link(DdsParams::Clock::kRealtime);
  auto& [master, slave] = link;
  struct Echo {
    SlaveEndpoint* endpoint;
    FeedbackFrame feedback{};
    static void Answer(const CommandFrame& command, void* context) noexcept {
      auto* echo = static_cast<Echo*>(context);
      echo->feedback.tick = command.tick;
      echo->feedback.record.ticks_done = command.tick * 3;
      echo->endpoint->Publish(echo->feedback);
    }
  } echo{&slave};
  slave.SetReceiveHook(&Echo::Answer, &echo);
  CommandFrame command{};
  FeedbackFrame answer;
  for (std::uint64_t tick = 0; tick < 200; ++tick) {
    command.tick = tick;
    ASSERT_TRUE(master.Publish(command));
    ASSERT_EQ(master.WaitFrame(tick, 2.0, &answer), WaitStatus::kReceived) << tick;
    EXPECT_EQ(answer.record.ticks_done, tick * 3);
  }
  EXPECT_EQ(slave.counters().frames_received, 200u);
  slave.SetReceiveHook(nullptr, nullptr);
  command.tick = 200;
  ASSERT_TRUE(master.Publish(command));
  EXPECT_EQ(master.WaitFrame(200, 0.2, &answer), WaitStatus::kTimeout);
}

// Real time: while frames come every 1 ms no deadline (20 ms) is missed in the steady part; a 300 ms pause of the
// publisher misses about 300/20 = 15. Bounds: >= 8 (a loaded machine may run the deadline timer late), <= 16.
TEST(EndpointTest, RealtimeCountsDeadlineMissesWhenThePublisherPauses) {
  DdsParams params = TestParams(DdsParams::Clock::kRealtime);
  params.deadline_s = 0.020;
  ConnectedPair link(params);
  auto& [master, slave] = link;
  CommandFrame frame{};
  CommandFrame received;
  for (std::uint64_t tick = 0; tick < 100; ++tick) {
    frame.tick = tick;
    ASSERT_TRUE(master.Publish(frame));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    slave.TakeNewest(&received);
  }
  const std::uint64_t before = slave.counters().deadline_misses;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::uint64_t during = slave.counters().deadline_misses - before;
  EXPECT_GE(during, 8u);
  EXPECT_LE(during, 16u);
  // The master's reader got no feedback at all: no instance, nothing to miss.
  EXPECT_EQ(master.counters().deadline_misses, 0u);
}

// An announcement reaches a peer that starts later (transient-local), its 100 kB scenario text intact.
TEST(EndpointTest, AnnouncementReachesALateJoinerIntact) {
  MasterEndpoint master(TestParams());
  common::RandomGenerator rng(11);
  Announcement own;
  own.session = "late-joiner";
  own.scenario_text.resize(100 * 1024);
  for (char& c : own.scenario_text) c = static_cast<char>(' ' + rng.NextU64() % 95);  // printable ASCII
  own.state = 2;
  const Announcement sent = master.Announce(own);
  EXPECT_EQ(sent.role, "master");
  EXPECT_EQ(sent.incarnation, master.incarnation());
  EXPECT_EQ(sent.protocol_version, kProtocolVersion);
  EXPECT_EQ(sent.clock, "lockstep");

  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  SlaveEndpoint slave(TestParams());
  Announcement peer;
  ASSERT_EQ(slave.WaitForPeer(5.0, &peer), WaitStatus::kReceived);
  EXPECT_EQ(peer.role, "master");
  EXPECT_EQ(peer.session, "late-joiner");
  EXPECT_EQ(peer.incarnation, master.incarnation());
  EXPECT_EQ(peer.state, 2u);
  EXPECT_FALSE(peer.has_initial_record);
  EXPECT_EQ(peer.scenario_text.size(), own.scenario_text.size());
  EXPECT_TRUE(peer.scenario_text == own.scenario_text);
}

// A slave announces its initial record; the master gets it bit for bit.
TEST(EndpointTest, AnnouncementCarriesTheInitialRecord) {
  MasterEndpoint master(TestParams());
  SlaveEndpoint slave(TestParams());
  DoubleStream values(5);
  Announcement own;
  own.has_initial_record = true;
  std::memset(static_cast<void*>(&own.initial_record), 0, sizeof own.initial_record);
  testing::Fill(values, &own.initial_record);
  slave.Announce(own);
  master.Announce(Announcement{});
  Announcement peer;
  ASSERT_EQ(master.WaitForPeer(5.0, &peer), WaitStatus::kReceived);
  EXPECT_EQ(peer.role, "slave");
  EXPECT_TRUE(peer.has_initial_record);
  EXPECT_TRUE(BitIdentical(peer.initial_record, own.initial_record));
}

void ExpectNothingCrosses(const DdsParams& master_params, const DdsParams& slave_params) {
  MasterEndpoint master(master_params);
  SlaveEndpoint slave(slave_params);
  master.Announce(Announcement{});
  slave.Announce(Announcement{});
  Announcement peer;
  EXPECT_EQ(slave.WaitForPeer(0.5, &peer), WaitStatus::kTimeout);
  EXPECT_EQ(master.WaitForPeer(0.1, &peer), WaitStatus::kTimeout);
  CommandFrame frame{};
  ASSERT_TRUE(master.Publish(frame));
  CommandFrame received;
  EXPECT_EQ(slave.WaitFrame(0, 0.2, &received), WaitStatus::kTimeout);
  EXPECT_EQ(slave.TakeNewest(&received), WaitStatus::kNothingNew);
  EXPECT_EQ(slave.counters().frames_received, 0u);
}

TEST(EndpointTest, DifferentPartitionsExchangeNothing) {
  DdsParams other = TestParams();
  other.partition += "-other";
  ExpectNothingCrosses(TestParams(), other);
}

TEST(EndpointTest, DifferentDomainsExchangeNothing) {
  DdsParams other = TestParams();
  other.domain_id = other.domain_id % 230 + 1;
  ASSERT_NE(other.domain_id, TestParams().domain_id);
  ExpectNothingCrosses(TestParams(), other);
}

// A slave that comes back as a new endpoint (a restarted process) is reported as a restarted peer; after
// WaitForPeer the master takes its frames.
TEST(EndpointTest, ANewIncarnationIsReportedAsARestartedPeer) {
  MasterEndpoint master(TestParams());
  std::uint64_t first_incarnation = 0;
  FeedbackFrame received;
  {
    SlaveEndpoint slave(TestParams());
    Handshake(master, slave);
    first_incarnation = slave.incarnation();
    FeedbackFrame frame{};
    frame.tick = 0;
    ASSERT_TRUE(slave.Publish(frame));
    ASSERT_EQ(master.WaitFrame(0, 2.0, &received), WaitStatus::kReceived);
    ASSERT_TRUE(slave.WaitForAcknowledgements(1.0));
  }
  SlaveEndpoint restarted(TestParams());
  ASSERT_NE(restarted.incarnation(), first_incarnation);
  restarted.Announce(Announcement{});
  Announcement peer;
  ASSERT_EQ(restarted.WaitForPeer(5.0, &peer), WaitStatus::kReceived);
  FeedbackFrame frame{};
  frame.tick = 0;
  ASSERT_TRUE(restarted.Publish(frame));
  ASSERT_EQ(master.WaitFrame(1, 2.0, &received), WaitStatus::kPeerRestarted);
  EXPECT_EQ(received.incarnation, restarted.incarnation());
  EXPECT_EQ(received.tick, 0u);

  ASSERT_EQ(master.WaitForPeer(5.0, &peer), WaitStatus::kReceived);
  EXPECT_EQ(peer.incarnation, restarted.incarnation());
  frame.tick = 1;
  ASSERT_TRUE(restarted.Publish(frame));
  ASSERT_EQ(master.WaitFrame(1, 2.0, &received), WaitStatus::kReceived);
  EXPECT_EQ(received.incarnation, restarted.incarnation());
}

// RequestStop from another thread wakes a blocked wait at once (a few ms; the bound allows for a loaded 2-core
// machine) and every later wait returns kStopped immediately.
TEST(EndpointTest, RequestStopWakesABlockedWait) {
  SlaveEndpoint slave(TestParams());
  WaitStatus status = WaitStatus::kReceived;
  Clock::time_point returned;
  std::thread waiter([&] {
    CommandFrame frame;
    status = slave.WaitFrame(0, 10.0, &frame);
    returned = Clock::now();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const Clock::time_point stopped = Clock::now();
  slave.RequestStop();
  waiter.join();
  const double wake_s = std::chrono::duration<double>(returned - stopped).count();
  EXPECT_EQ(status, WaitStatus::kStopped);
  EXPECT_LT(wake_s, 0.05);
  std::printf("woken %.3f ms after RequestStop\n", wake_s * 1e3);
  EXPECT_TRUE(slave.stop_requested());

  const Clock::time_point start = Clock::now();
  Announcement peer;
  CommandFrame frame;
  EXPECT_EQ(slave.WaitForPeer(10.0, &peer), WaitStatus::kStopped);
  EXPECT_EQ(slave.WaitFrame(0, 10.0, &frame), WaitStatus::kStopped);
  EXPECT_EQ(slave.TakeNewest(&frame), WaitStatus::kStopped);
  EXPECT_LT(SecondsSince(start), 0.05);
}

// A peer on the other clock is reported at once (its streams cannot match): the caller refuses it by its fields.
TEST(EndpointTest, APeerOnTheOtherClockIsReportedWithoutMatching) {
  MasterEndpoint master(TestParams(DdsParams::Clock::kLockstep));
  SlaveEndpoint slave(TestParams(DdsParams::Clock::kRealtime));
  master.Announce(Announcement{});
  slave.Announce(Announcement{});
  Announcement peer;
  ASSERT_EQ(master.WaitForPeer(5.0, &peer), WaitStatus::kReceived);
  EXPECT_EQ(peer.clock, "realtime");
}

TEST(EndpointTest, WaitForPeerTimesOutWithoutAPeer) {
  MasterEndpoint master(TestParams());
  master.Announce(Announcement{});
  const Clock::time_point start = Clock::now();
  Announcement peer;
  EXPECT_EQ(master.WaitForPeer(0.2, &peer), WaitStatus::kTimeout);
  EXPECT_GE(SecondsSince(start), 0.2);
  EXPECT_LT(SecondsSince(start), 1.0);
}

TEST(EndpointTest, Names) {
  EXPECT_EQ(WaitStatusName(WaitStatus::kPeerRestarted), "peer_restarted");
  EXPECT_EQ(ConfigSourceName(ConfigSource::kEmbeddedLoopback), "embedded_loopback");
  EXPECT_EQ(RoleName(Role::kSlave), "slave");
}

}  // namespace
}  // namespace nanoteleop::teleop_dds
