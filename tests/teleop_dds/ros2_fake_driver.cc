// Test-only: a fake ROS 2 haptic-device driver, a plain Cyclone DDS program that knows nothing of nanoteleop (it links
// only Cyclone and the types of tests/teleop_dds/idl/ros2_wire.idl), run by ros2_device_test.cc as a separate
// process. Like a ROS 2 driver of an impedance device it publishes its handle pose (geometry_msgs/PoseStamped, best
// effort) and subscribes to the wrench it renders (geometry_msgs/WrenchStamped, reliable keep-last 10, the ROS 2
// default profile). Its configuration comes from CYCLONEDDS_URI, which the test sets.
//
//   ros2_fake_driver ramp DOMAIN POSE_TOPIC VX VY VZ
//     Publishes the position v·t every 2 ms, stamped t = 1000 s + 2 ms·n (n = 0, 1, …), until its standard input
//     closes (at most 10 s).
//   ros2_fake_driver render DOMAIN POSE_TOPIC WRENCH_TOPIC FRAME SIGN STIFFNESS PEAK
//     For each pose p_k of a fixed list (kPoses), publishes p_k every 1 ms with header.stamp.sec = k + 1 until a
//     wrench stamped with sec = k + 1 arrives (the device stamps its wrench with the pose it answers), and checks
//     it: frame_id = FRAME, force = SIGN·clamp(−STIFFNESS·p_k, PEAK) (the test's virtual spring, its magnitude
//     clamped to PEAK with the direction kept; relative tolerance 1e-12, the summation order of a norm), torque 0.
//     Prints one line per pose, `pose K force FX FY FZ frame FRAME ok|wrong`, then stops publishing and exits: 0
//     when every wrench was right, 1 otherwise or when one did not come within 10 s.

#include <dds/dds.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ros2_wire.h"

namespace {

using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using WrenchStamped = geometry_msgs_msg_dds__WrenchStamped_;

constexpr auto kMaxRun = std::chrono::seconds(10);

// Inside the workspace, on every axis and both signs; the last one's spring force exceeds any peak of the test.
constexpr std::array<std::array<double, 3>, 4> kPoses = {{
    {0.001, 0.0, 0.0},
    {0.0, -0.002, 0.0005},
    {-0.0003, 0.0004, -0.0012},
    {0.02, -0.03, 0.04},
}};

dds_entity_t CreatePoseWriter(dds_entity_t participant, const char* topic_name) {
  const dds_entity_t topic =
      dds_create_topic(participant, &geometry_msgs_msg_dds__PoseStamped__desc, topic_name, nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t writer = topic < 0 ? topic : dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) std::fprintf(stderr, "ros2_fake_driver: cannot create the writer of %s\n", topic_name);
  return writer;
}

bool StdinClosed(int wait_ms) {
  pollfd fd{STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, wait_ms) <= 0) return false;
  char c = 0;
  return read(STDIN_FILENO, &c, 1) <= 0;
}

int Ramp(dds_entity_t participant, const char* pose_topic, char** values) {
  const double v[3] = {std::strtod(values[0], nullptr), std::strtod(values[1], nullptr),
                       std::strtod(values[2], nullptr)};
  const dds_entity_t writer = CreatePoseWriter(participant, pose_topic);
  if (writer < 0) return 1;
  char frame[] = "fake_base";
  PoseStamped pose{};
  pose.header.frame_id = frame;
  pose.pose.orientation.w = 1.0;
  const auto start = std::chrono::steady_clock::now();
  for (long n = 0; !StdinClosed(2) && std::chrono::steady_clock::now() - start < kMaxRun; ++n) {
    const double t = 2e-3 * static_cast<double>(n);
    pose.header.stamp.sec = 1000 + static_cast<int32_t>(n / 500);
    pose.header.stamp.nanosec = static_cast<uint32_t>((n % 500) * 2'000'000);
    pose.pose.position.x = v[0] * t;
    pose.pose.position.y = v[1] * t;
    pose.pose.position.z = v[2] * t;
    dds_write(writer, &pose);
  }
  return 0;
}

std::array<double, 3> Expected(const std::array<double, 3>& p, double sign, double stiffness, double peak) {
  std::array<double, 3> f = {-stiffness * p[0], -stiffness * p[1], -stiffness * p[2]};
  const double norm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const double clamp = norm > peak ? peak / norm : 1.0;
  for (double& c : f) c *= clamp * sign;
  return f;
}

bool Near(double got, double want) { return std::abs(got - want) <= 1e-12 * std::max(std::abs(want), 1e-9); }

int Render(dds_entity_t participant, char** args) {
  const char* pose_topic = args[0];
  const char* wrench_topic = args[1];
  const std::string frame = args[2];
  const double sign = std::strtod(args[3], nullptr);
  const double stiffness = std::strtod(args[4], nullptr);
  const double peak = std::strtod(args[5], nullptr);
  const dds_entity_t writer = CreatePoseWriter(participant, pose_topic);
  const dds_entity_t topic =
      dds_create_topic(participant, &geometry_msgs_msg_dds__WrenchStamped__desc, wrench_topic, nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = topic < 0 ? topic : dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0 || reader < 0) {
    std::fprintf(stderr, "ros2_fake_driver: cannot create the reader of %s\n", wrench_topic);
    return 1;
  }
  char pose_frame[] = "fake_base";
  PoseStamped pose{};
  pose.header.frame_id = pose_frame;
  pose.pose.orientation.w = 1.0;
  bool all_right = true;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < kPoses.size(); ++k) {
    const std::array<double, 3>& p = kPoses[k];
    pose.pose.position.x = p[0];
    pose.pose.position.y = p[1];
    pose.pose.position.z = p[2];
    pose.header.stamp.sec = static_cast<int32_t>(k + 1);
    bool answered = false;
    for (uint32_t n = 0; !answered; ++n) {
      if (std::chrono::steady_clock::now() - start > kMaxRun) {
        std::printf("pose %zu no wrench\n", k);
        return 1;
      }
      pose.header.stamp.nanosec = n % 1'000'000'000U;
      dds_write(writer, &pose);
      dds_sleepfor(DDS_MSECS(1));
      void* samples[10] = {nullptr};
      dds_sample_info_t infos[10];
      const dds_return_t taken = dds_take(reader, samples, infos, 10, 10);
      for (dds_return_t i = 0; i < taken && !answered; ++i) {
        const auto& wrench = *static_cast<const WrenchStamped*>(samples[i]);
        if (!infos[i].valid_data || wrench.header.stamp.sec != static_cast<int32_t>(k + 1)) continue;
        answered = true;
        const std::array<double, 3> want = Expected(p, sign, stiffness, peak);
        const geometry_msgs_msg_dds__Vector3_& f = wrench.wrench.force;
        const geometry_msgs_msg_dds__Vector3_& torque = wrench.wrench.torque;
        const bool right = Near(f.x, want[0]) && Near(f.y, want[1]) && Near(f.z, want[2]) &&
                           frame == wrench.header.frame_id && torque.x == 0.0 && torque.y == 0.0 && torque.z == 0.0;
        std::printf("pose %zu force %.17g %.17g %.17g frame %s %s\n", k, f.x, f.y, f.z, wrench.header.frame_id,
                    right ? "ok" : "wrong");
        all_right = all_right && right;
      }
      if (taken > 0) dds_return_loan(reader, samples, taken);
    }
  }
  std::fflush(stdout);
  return all_right ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (!((mode == "ramp" && argc == 7) || (mode == "render" && argc == 9))) {
    std::fprintf(stderr,
                 "usage: ros2_fake_driver ramp DOMAIN POSE_TOPIC VX VY VZ | render DOMAIN POSE_TOPIC WRENCH_TOPIC "
                 "FRAME SIGN STIFFNESS PEAK\n");
    return 2;
  }
  const auto domain = static_cast<dds_domainid_t>(std::strtoul(argv[2], nullptr, 10));
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "ros2_fake_driver: cannot create a participant on domain %u\n", domain);
    return 1;
  }
  const int status = mode == "ramp" ? Ramp(participant, argv[3], argv + 4) : Render(participant, argv + 3);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  return status;
}
