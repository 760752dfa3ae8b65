// The ROS 2 wire format of teleop_dds/ros2_topics.h, checked by a plain Cyclone DDS program that knows nothing of
// nanoteleop (tests/teleop_dds/ros2_wire_peer.cc with its own copy of the ROS 2 types), run as a separate process:
// the topic and type names its DCPSPublication reader sees, the QoS and data representation offered, and the raw
// bytes of a sample (encapsulation, XCDR1 offsets and alignment, every double bit for bit); and a PoseStamped from
// its plain writer arriving as p_MH.
//
// DDS domains 181–186, one per test, so ctest -j2 never crosses them. This process has CYCLONEDDS_URI unset (the
// module's embedded loopback config); the peer gets a loopback config of its own in CYCLONEDDS_URI.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "teleop_dds/ros2_topics.h"
#include "tests/teleop_dds/ros2_peer_support.h"

namespace nanoteleop::teleop_dds {
namespace {

std::string PeerCommand(const std::string& arguments) {
  return testing::PeerCommand(NANOTELEOP_ROS2_WIRE_PEER, arguments);
}

struct PeerRead {
  int exit_status = -1;
  std::string publication;           // the "publication ..." line without its first word
  std::vector<unsigned char> bytes;  // the serialized sample
};

// Runs the peer's reader on `dds_topic` while `publish` runs every 2 ms on another thread, until the peer exits.
PeerRead ReadWhilePublishing(int domain, const std::string& dds_topic, const std::string& type,
                             const std::function<void()>& publish) {
  FILE* peer = popen(PeerCommand("read " + std::to_string(domain) + " " + dds_topic + " " + type).c_str(), "r");
  if (peer == nullptr) return {};
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    while (!stop.load()) {
      publish();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  PeerRead result;
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, peer) != nullptr) output += buffer;
  const int status = pclose(peer);
  stop = true;
  publisher.join();
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("publication ", 0) == 0) result.publication = line.substr(12);
    if (line.rfind("cdr ", 0) == 0) {
      std::istringstream fields(line.substr(4));
      std::size_t size = 0;
      std::string hex;
      fields >> size >> hex;
      for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
        result.bytes.push_back(static_cast<unsigned char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
      }
      EXPECT_EQ(result.bytes.size(), size);
    }
  }
  return result;
}

template <typename T>
T At(const std::vector<unsigned char>& bytes, std::size_t offset) {  // little endian, as the encapsulation says
  T value{};
  if (offset + sizeof(T) <= bytes.size()) std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// XCDR1 layout of a stamped message with frame_id `frame` (offsets from the start of the serialized sample: the
// 4-byte encapsulation header, then the body, aligned from the body's start): sec @4, nanosec @8, the string's
// length (with its NUL) @12, its characters @16, then the doubles at the next multiple of 8 of the body offset.
struct StampedLayout {
  std::size_t string_length;
  std::size_t first_double;
};
StampedLayout LayoutOf(const std::string& frame) {
  const std::size_t string_length = frame.size() + 1;
  const std::size_t body_end_of_header = 8 + 4 + string_length;
  return {string_length, 4 + (body_end_of_header + 7) / 8 * 8};
}

void ExpectHeader(const std::vector<unsigned char>& bytes, std::int32_t sec, std::uint32_t nanosec,
                  const std::string& frame) {
  ASSERT_GE(bytes.size(), 16 + frame.size() + 1);
  EXPECT_EQ(bytes[0], 0x00);  // encapsulation CDR_LE = 0x0001 (big-endian id), options 0
  EXPECT_EQ(bytes[1], 0x01);
  EXPECT_EQ(bytes[2], 0x00);
  EXPECT_EQ(bytes[3], 0x00);
  EXPECT_EQ(At<std::int32_t>(bytes, 4), sec);
  EXPECT_EQ(At<std::uint32_t>(bytes, 8), nanosec);
  EXPECT_EQ(At<std::uint32_t>(bytes, 12), frame.size() + 1);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data() + 16), frame.size()), frame);
  EXPECT_EQ(bytes[16 + frame.size()], 0x00);
}

void ExpectDoubles(const std::vector<unsigned char>& bytes, std::size_t offset, const std::vector<double>& values) {
  ASSERT_EQ(bytes.size(), offset + 8 * values.size());  // nothing after the last double
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(Bits(At<double>(bytes, offset + 8 * i)), Bits(values[i])) << "double " << i;
  }
}

// 12.345678901 s, the stamp every out-stream test publishes.
constexpr double kTime_s = 12.345678901;
constexpr std::int32_t kSec = 12;
constexpr std::uint32_t kNanosec = 345'678'901;

// What the peer must see of one out stream: its publication, and a sample stamped kTime_s with `frame` and
// `doubles`, `size` bytes in all.
struct OnTheWire {
  std::string dds_topic;
  std::string type;  // geometry_msgs type: "WrenchStamped", "PointStamped"
  std::string reliability;
  std::string frame;
  std::vector<double> doubles;
  std::size_t size;
};

void ExpectOnTheWire(int domain, const OnTheWire& expected, const std::function<void()>& publish) {
  const PeerRead read = ReadWhilePublishing(domain, expected.dds_topic, expected.type, publish);
  ASSERT_EQ(read.exit_status, 0);
  EXPECT_EQ(read.publication, "topic=" + expected.dds_topic + " type=geometry_msgs::msg::dds_::" + expected.type +
                                  "_ reliability=" + expected.reliability +
                                  " durability=volatile representation=0");  // 0 = XCDR1 only
  ExpectHeader(read.bytes, kSec, kNanosec, expected.frame);
  ExpectDoubles(read.bytes, LayoutOf(expected.frame).first_double, expected.doubles);
  EXPECT_EQ(read.bytes.size(), expected.size);
}

// "slave_stage" + NUL = 12 bytes: the header ends at body offset 24, already 8-aligned; 4 + 24 + 6·8 = 76 bytes.
TEST(Ros2WireTest, TipWrenchIsAWrenchStampedInXcdr1) {
  EXPECT_EQ(LayoutOf("slave_stage").first_double, 28u);
  Ros2TopicParams params;
  params.domain_id = 181;
  Ros2Topics topics(params);
  const teleop::WireVector3 f_T_S = {1.5e-9, -2.25e-9, 3.0000000000000004e-9};
  ExpectOnTheWire(181,
                  {"rt/nanoteleop/tip_wrench", "WrenchStamped", "best_effort", "slave_stage",
                   {f_T_S[0], f_T_S[1], f_T_S[2], 0.0, 0.0, 0.0}, 76},
                  [&] { topics.PublishTipWrench(kTime_s, f_T_S); });
}

// A configured name maps to its own DDS topic; the handle wrench is reliable (the ROS 2 default profile).
TEST(Ros2WireTest, HandleWrenchOnAConfiguredTopicIsReliable) {
  Ros2TopicParams params;
  params.domain_id = 182;
  params.topics.handle_wrench = "/lab2/haptic/force_command";
  Ros2Topics topics(params);
  const teleop::WireVector3 f_A_M = {-0.0, 0.125, -1.75};
  ExpectOnTheWire(182,
                  {"rt/lab2/haptic/force_command", "WrenchStamped", "reliable", "master_base",
                   {f_A_M[0], f_A_M[1], f_A_M[2], 0.0, 0.0, 0.0}, 76},
                  [&] { topics.PublishHandleWrench(kTime_s, f_A_M); });
}

TEST(Ros2WireTest, TipPositionIsAPointStamped) {
  Ros2TopicParams params;
  params.domain_id = 183;
  Ros2Topics topics(params);
  const teleop::WireVector3 p_ST = {1.0e-6, -2.5e-7, 4.9406564584124654e-324};  // the last one subnormal
  ExpectOnTheWire(183,
                  {"rt/nanoteleop/tip_position", "PointStamped", "best_effort", "slave_stage",
                   {p_ST[0], p_ST[1], p_ST[2]}, 52},
                  [&] { topics.PublishTipPosition(kTime_s, p_ST); });
}

// "sample_surface" + NUL = 15 bytes: the header ends at body offset 27, padded to 32 before the doubles; 4 + 32 +
// 3·8 = 60 bytes.
TEST(Ros2WireTest, TipGapIsAPointStampedAfterAlignmentPadding) {
  EXPECT_EQ(LayoutOf("sample_surface").first_double, 36u);
  Ros2TopicParams params;
  params.domain_id = 184;
  Ros2Topics topics(params);
  const double gap_m = 1.65e-10;
  ExpectOnTheWire(184,
                  {"rt/nanoteleop/tip_gap", "PointStamped", "best_effort", "sample_surface", {0.0, 0.0, gap_m}, 60},
                  [&] { topics.PublishTipGap(kTime_s, gap_m); });
}

// A plain best-effort PoseStamped writer (as a ROS 2 device driver publishes with the sensor-data profile): its
// position arrives as p_MH bit for bit, its stamp as s; the orientation is not used.
TEST(Ros2WireTest, DevicePoseFromAPlainWriterArrivesAsHandlePosition) {
  Ros2TopicParams params;
  params.domain_id = 185;
  Ros2Topics topics(params);
  const std::string values = "0.012 -0.0345 0.0678901 1735123456 999999999";  // x y z (m), sec, nanosec
  FILE* peer = popen(PeerCommand("write-pose 185 rt/nanoteleop/device_pose " + values).c_str(), "w");
  ASSERT_NE(peer, nullptr);
  Ros2DevicePose pose;
  bool taken = false;
  const auto start = std::chrono::steady_clock::now();
  while (!taken && std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) {
    taken = topics.TakeDevicePose(&pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const int matched = topics.MatchedPeers(Ros2Stream::kDevicePose);
  pclose(peer);  // closes the peer's standard input: it stops writing
  ASSERT_TRUE(taken);
  EXPECT_EQ(matched, 1);
  EXPECT_EQ(Bits(pose.p_MH[0]), Bits(0.012));
  EXPECT_EQ(Bits(pose.p_MH[1]), Bits(-0.0345));
  EXPECT_EQ(Bits(pose.p_MH[2]), Bits(0.0678901));
  EXPECT_EQ(pose.stamp_s, 1735123456 + 999999999 * 1e-9);
  EXPECT_GE(topics.counters().poses_taken, 1u);
  EXPECT_EQ(topics.counters().poses_dropped, 0u);
}

// A pose with a non-finite position is dropped and counted, never handed on.
TEST(Ros2WireTest, DevicePoseWithANonFinitePositionIsDropped) {
  Ros2TopicParams params;
  params.domain_id = 186;
  Ros2Topics topics(params);
  FILE* peer = popen(PeerCommand("write-pose 186 rt/nanoteleop/device_pose 0.01 nan 0.02 1 0").c_str(), "w");
  ASSERT_NE(peer, nullptr);
  Ros2DevicePose pose{-1.0, {}};
  bool taken = false;
  const auto start = std::chrono::steady_clock::now();
  while (topics.counters().poses_dropped < 3 && std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) {
    taken = taken || topics.TakeDevicePose(&pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  pclose(peer);
  EXPECT_GE(topics.counters().poses_dropped, 3u);
  EXPECT_FALSE(taken);
  EXPECT_EQ(pose.stamp_s, -1.0);  // untouched
  EXPECT_EQ(topics.counters().poses_taken, 0u);
}

}  // namespace
}  // namespace nanoteleop::teleop_dds
