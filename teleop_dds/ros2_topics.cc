#include "teleop_dds/ros2_topics.h"

#include <dds/dds.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "common/validation.h"
#include "geometry_msgs/msg/PointStamped.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/WrenchStamped.h"
#include "teleop_dds/internal/dds_entity.h"
#include "teleop_dds/internal/domain_reference.h"

namespace nanoteleop::teleop_dds {
namespace {

using PointStamped = geometry_msgs_msg_dds__PointStamped_;
using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using WrenchStamped = geometry_msgs_msg_dds__WrenchStamped_;

// ROS 2 QoS profiles (rmw's qos_profiles.h): history depths.
constexpr int kSensorDataDepth = 5;
constexpr int kDefaultDepth = 10;

[[noreturn]] void ThrowDds(std::string_view what, dds_return_t code, std::uint32_t domain_id) {
  throw common::Error("teleop_dds: ROS 2 topics: cannot create " + std::string(what) + ": " +
                      dds_strretcode(code) + " (domain " + std::to_string(domain_id) + ")");
}

dds_qos_t* CreateQos(Ros2QosProfile profile) {
  dds_qos_t* qos = dds_create_qos();
  if (profile == Ros2QosProfile::kSensorData) {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, kSensorDataDepth);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, 0);  // max_blocking_time 0: never block the tick
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, kDefaultDepth);
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

struct StreamInfo {
  Ros2Stream stream;
  std::string_view name;
  std::string_view type_name;
  Ros2QosProfile qos;
  const dds_topic_descriptor_t* type;
  std::string teleop::Ros2TopicNames::*topic;
  bool out;  // written here (else read)
};
constexpr std::size_t kNumStreams = 5;
const std::array<StreamInfo, kNumStreams> kStreams = {{
    {Ros2Stream::kTipWrench, "tip_wrench", "geometry_msgs/msg/WrenchStamped", Ros2QosProfile::kSensorData,
     &geometry_msgs_msg_dds__WrenchStamped__desc, &teleop::Ros2TopicNames::tip_wrench, true},
    {Ros2Stream::kHandleWrench, "handle_wrench", "geometry_msgs/msg/WrenchStamped", Ros2QosProfile::kDefault,
     &geometry_msgs_msg_dds__WrenchStamped__desc, &teleop::Ros2TopicNames::handle_wrench, true},
    {Ros2Stream::kTipPosition, "tip_position", "geometry_msgs/msg/PointStamped", Ros2QosProfile::kSensorData,
     &geometry_msgs_msg_dds__PointStamped__desc, &teleop::Ros2TopicNames::tip_position, true},
    {Ros2Stream::kTipGap, "tip_gap", "geometry_msgs/msg/PointStamped", Ros2QosProfile::kSensorData,
     &geometry_msgs_msg_dds__PointStamped__desc, &teleop::Ros2TopicNames::tip_gap, true},
    {Ros2Stream::kDevicePose, "device_pose", "geometry_msgs/msg/PoseStamped", Ros2QosProfile::kSensorData,
     &geometry_msgs_msg_dds__PoseStamped__desc, &teleop::Ros2TopicNames::device_pose, false},
}};
const StreamInfo& Info(Ros2Stream stream) { return kStreams[static_cast<std::size_t>(stream)]; }

// x, y, z of a geometry_msgs Vector3_ or Point_.
template <typename Xyz>
void SetXyz(Xyz& xyz, const teleop::WireVector3& v) {
  xyz.x = v[0];
  xyz.y = v[1];
  xyz.z = v[2];
}

template <typename Sample>
void SetStamp(Sample& sample, const Ros2Stamp& stamp) {
  sample.header.stamp.sec = stamp.sec;
  sample.header.stamp.nanosec = stamp.nanosec;
}

}  // namespace

std::optional<Ros2Stamp> ToRos2Stamp(double time_s) noexcept {
  constexpr double kMaxSec = std::numeric_limits<std::int32_t>::max();
  if (!(time_s >= 0.0) || !std::isfinite(time_s)) return std::nullopt;  // NaN fails the comparison
  const double whole = std::floor(time_s);
  if (whole > kMaxSec) return std::nullopt;
  auto sec = static_cast<std::int64_t>(whole);
  long long nanosec = std::llround((time_s - whole) * 1e9);  // time_s − whole is exact, in [0, 1)
  if (nanosec >= 1'000'000'000) {
    ++sec;
    nanosec -= 1'000'000'000;
  }
  if (sec > std::numeric_limits<std::int32_t>::max()) return std::nullopt;
  return Ros2Stamp{static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(nanosec)};
}

double Ros2StampSeconds(const Ros2Stamp& stamp) noexcept { return stamp.sec + stamp.nanosec * 1e-9; }

std::string_view Ros2QosProfileName(Ros2QosProfile profile) noexcept {
  return profile == Ros2QosProfile::kSensorData ? "sensor_data" : "default";
}

std::string_view Ros2StreamName(Ros2Stream stream) noexcept { return Info(stream).name; }
Ros2QosProfile Ros2StreamQos(Ros2Stream stream) noexcept { return Info(stream).qos; }
std::string_view Ros2StreamTypeName(Ros2Stream stream) noexcept { return Info(stream).type_name; }

void Ros2TopicParams::ValidateOrThrow() const {
  common::Validator("Ros2TopicParams")
      .InClosedRange("domain_id", static_cast<double>(domain_id), "", 0.0, static_cast<double>(kMaxDomainId));
  topics.ValidateOrThrow();
  if (handle_wrench_frame_id.empty()) {
    throw common::ValidationError("Ros2TopicParams.handle_wrench_frame_id (\"\") must not be empty");
  }
}

struct Ros2Topics::Impl {
  explicit Impl(const Ros2TopicParams& params)
      : domain_id((params.ValidateOrThrow(), params.domain_id)),
        domain(domain_id, "domain " + std::to_string(domain_id) + ", ROS 2 topics"),
        participant(Checked(dds_create_participant(domain_id, nullptr, nullptr), "the participant")),
        master_base_frame(params.handle_wrench_frame_id) {
    for (const StreamInfo& info : kStreams) {
      const std::string dds_name =
          teleop::Ros2TopicToDdsTopic("Ros2TopicNames." + std::string(info.name), params.topics.*info.topic);
      const dds_entity_t topic = Checked(
          dds_create_topic(participant.get(), info.type, dds_name.c_str(), nullptr, nullptr), "topic " + dds_name);
      dds_qos_t* qos = CreateQos(info.qos);
      // On the participant itself: its default publisher/subscriber, which has no partition (ROS 2 uses none).
      const dds_entity_t entity = info.out ? dds_create_writer(participant.get(), topic, qos, nullptr)
                                           : dds_create_reader(participant.get(), topic, qos, nullptr);
      dds_delete_qos(qos);
      endpoint[static_cast<std::size_t>(info.stream)] =
          Checked(entity, (info.out ? "the writer of " : "the reader of ") + dds_name);
    }
    // The samples lend their frame_id to the writer, which never takes ownership (stored once, here).
    tip_wrench_sample.header.frame_id = slave_stage_frame.data();
    handle_wrench_sample.header.frame_id = master_base_frame.data();
    tip_position_sample.header.frame_id = slave_stage_frame.data();
    tip_gap_sample.header.frame_id = sample_surface_frame.data();
    // The writer registers its (keyless, so only) instance once and holds it: otherwise every write creates Cyclone's
    // instance entry and hands it to the garbage collector again, two mallocs per write.
    Register(Ros2Stream::kTipWrench, &tip_wrench_sample);
    Register(Ros2Stream::kHandleWrench, &handle_wrench_sample);
    Register(Ros2Stream::kTipPosition, &tip_position_sample);
    Register(Ros2Stream::kTipGap, &tip_gap_sample);
  }

  dds_entity_t Checked(dds_entity_t entity, std::string_view what) const {
    if (entity < 0) ThrowDds(what, entity, domain_id);
    return entity;
  }

  void Register(Ros2Stream stream, const void* sample) {
    dds_instance_handle_t instance = 0;
    const dds_return_t code = dds_register_instance(Endpoint(stream), &instance, sample);
    if (code != DDS_RETCODE_OK) ThrowDds("the instance of " + std::string(Ros2StreamName(stream)), code, domain_id);
  }

  dds_entity_t Endpoint(Ros2Stream stream) const noexcept { return endpoint[static_cast<std::size_t>(stream)]; }

  template <typename Sample>
  bool Write(Ros2Stream stream, Sample& sample, double time_s) noexcept {
    const std::optional<Ros2Stamp> stamp = ToRos2Stamp(time_s);
    bool written = false;
    if (stamp) {
      SetStamp(sample, *stamp);
      written = dds_write(Endpoint(stream), &sample) == DDS_RETCODE_OK;
    }
    ++(written ? counters.published : counters.refused);
    return written;
  }

  std::uint32_t domain_id;
  internal::DomainReference domain;  // declared before the participant: released after it is deleted
  internal::DdsEntity participant;
  std::array<dds_entity_t, kNumStreams> endpoint{};  // writers and the reader, children of the participant
  std::string slave_stage_frame = "slave_stage";
  std::string master_base_frame;  // Ros2TopicParams::handle_wrench_frame_id
  std::string sample_surface_frame = "sample_surface";
  WrenchStamped tip_wrench_sample{};
  WrenchStamped handle_wrench_sample{};
  PointStamped tip_position_sample{};
  PointStamped tip_gap_sample{};
  Ros2Counters counters;
};

Ros2Topics::Ros2Topics(const Ros2TopicParams& params) : impl_(std::make_unique<Impl>(params)) {}
Ros2Topics::~Ros2Topics() = default;

bool Ros2Topics::PublishTipWrench(double time_s, const teleop::WireVector3& f_T_S) noexcept {
  SetXyz(impl_->tip_wrench_sample.wrench.force, f_T_S);
  return impl_->Write(Ros2Stream::kTipWrench, impl_->tip_wrench_sample, time_s);
}

bool Ros2Topics::PublishHandleWrench(double time_s, const teleop::WireVector3& f_A_M) noexcept {
  SetXyz(impl_->handle_wrench_sample.wrench.force, f_A_M);
  return impl_->Write(Ros2Stream::kHandleWrench, impl_->handle_wrench_sample, time_s);
}

bool Ros2Topics::PublishTipPosition(double time_s, const teleop::WireVector3& p_ST) noexcept {
  SetXyz(impl_->tip_position_sample.point, p_ST);
  return impl_->Write(Ros2Stream::kTipPosition, impl_->tip_position_sample, time_s);
}

bool Ros2Topics::PublishTipGap(double time_s, double gap_m) noexcept {
  SetXyz(impl_->tip_gap_sample.point, {0.0, 0.0, gap_m});  // the surface point below the tip
  return impl_->Write(Ros2Stream::kTipGap, impl_->tip_gap_sample, time_s);
}

bool Ros2Topics::TakeDevicePose(Ros2DevicePose* out) noexcept {
  std::array<void*, kSensorDataDepth> samples{};  // null: Cyclone lends its own buffers
  std::array<dds_sample_info_t, kSensorDataDepth> infos{};
  const dds_entity_t reader = impl_->Endpoint(Ros2Stream::kDevicePose);
  const dds_return_t n = dds_take(reader, samples.data(), infos.data(), samples.size(), kSensorDataDepth);
  if (n <= 0) return false;
  bool taken = false;
  for (dds_return_t i = 0; i < n; ++i) {  // oldest first: the last valid one is the newest
    if (!infos[i].valid_data) continue;
    const auto& sample = *static_cast<const PoseStamped*>(samples[i]);
    const geometry_msgs_msg_dds__Point_& p = sample.pose.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        sample.header.stamp.nanosec >= 1'000'000'000U) {
      ++impl_->counters.poses_dropped;
      continue;
    }
    out->stamp_s = Ros2StampSeconds({sample.header.stamp.sec, sample.header.stamp.nanosec});
    out->p_MH = {p.x, p.y, p.z};
    taken = true;
  }
  dds_return_loan(reader, samples.data(), n);
  if (taken) ++impl_->counters.poses_taken;
  return taken;
}

int Ros2Topics::MatchedPeers(Ros2Stream stream) const noexcept {
  const dds_entity_t endpoint = impl_->Endpoint(stream);
  if (Info(stream).out) {
    dds_publication_matched_status_t status{};
    return dds_get_publication_matched_status(endpoint, &status) == DDS_RETCODE_OK
               ? static_cast<int>(status.current_count)
               : -1;
  }
  dds_subscription_matched_status_t status{};
  return dds_get_subscription_matched_status(endpoint, &status) == DDS_RETCODE_OK
             ? static_cast<int>(status.current_count)
             : -1;
}

const Ros2Counters& Ros2Topics::counters() const noexcept { return impl_->counters; }

ConfigSource Ros2Topics::config_source() const noexcept { return impl_->domain.source(); }

}  // namespace nanoteleop::teleop_dds
