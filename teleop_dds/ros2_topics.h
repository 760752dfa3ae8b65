#pragma once
/// The ROS 2 side of the DDS transport: plain DDS writers and a reader that follow ROS 2's wire rules, so ROS 2
/// tools (`ros2 topic echo`) and ROS 2 haptic-device drivers join a session without a bridge (docs/distributed.md
/// "ROS 2"). No Cyclone type appears in this header (the entities live behind a pimpl).
///
/// Wire rules (as rmw_cyclonedds maps a ROS 2 message; ROS 2 design article "Topic and Service name mapping to
/// DDS"):
///   - topic: ROS `/a/b` is DDS `rt/a/b` (teleop/ros2_names.h, which also states the name rules);
///   - type: `pkg/msg/Name` is the IDL struct `pkg::msg::dds_::Name_` (teleop_dds/idl/ros2/<pkg>/msg/<Name>.idl),
///     `@final`, field names and order exactly as in the ROS 2 .msg, no key;
///   - data representation XCDR1 only (encapsulation CDR_LE 0x0001, doubles 8-byte aligned), forced on every
///     writer and reader here: rmw_cyclonedds uses only the classic CDR;
///   - no partition (ROS 2 uses none): these writers and the reader hang off their own participant's default
///     publisher and subscriber, never the session's partitioned ones;
///   - QoS: the ROS 2 profiles of rmw's qos_profiles.h, volatile and with the default (infinite) deadline and
///     lifespan —
///       sensor data  BEST_EFFORT, KEEP_LAST 5   (rmw_qos_profile_sensor_data)
///       default      RELIABLE,    KEEP_LAST 10  (rmw_qos_profile_default)
///
/// Streams (frames: M = master base, S = slave stage, T = tip, H = handle; docs/conventions.md):
///
///   stream         dir  ROS 2 type                   frame_id          content                       QoS
///   tip_wrench     out  geometry_msgs/WrenchStamped  "slave_stage"     force f_T_S (N, tip scale)    sensor data
///   handle_wrench  out  geometry_msgs/WrenchStamped  "master_base" (*) force f_A_M (N)               default
///   tip_position   out  geometry_msgs/PointStamped   "slave_stage"     point p_ST (m)                sensor data
///   tip_gap        out  geometry_msgs/PointStamped   "sample_surface"  point (0, 0, d) (m)           sensor data
///   device_pose    in   geometry_msgs/PoseStamped    (not checked)     position -> p_MH (m, in M)    sensor data
///   (torques are 0; (*) Ros2TopicParams::handle_wrench_frame_id, "master_base" unless a device driver wants another)
///
/// Why these QoS: the tip streams are measurements at the loop rate, where the newest value is what counts — the
/// sensor-data profile every ROS 2 sensor driver uses (`ros2 topic echo` adapts to it). The handle wrench is the
/// force a ROS device driver subscribes to and renders; drivers subscribe with the default profile, and a
/// RELIABLE reader does not match a BEST_EFFORT writer, so it is written RELIABLE (which also serves best-effort
/// readers). The device pose reader is BEST_EFFORT, which matches both a best-effort and a reliable driver.
/// The reliable writer's max_blocking_time is 0: with KEEP_LAST 10 on a keyless topic its history never fills, and
/// should Cyclone's flow control ever hold it, the write is refused (false) rather than block the tick.
///
/// The gap d is a PointStamped (0, 0, d) in the frame "sample_surface" — the point of the sample surface below the
/// tip, z along the surface normal —, so it carries the tick's stamp like the other streams (std_msgs/Float64 has no
/// header, and ROS 2 marks the std_msgs primitives as not meant for lasting interfaces) and keeps double precision
/// (sensor_msgs/Range is float32 and describes an ultrasound or infrared ranger).
///
/// The device pose: the position is p_MH in M (m); the orientation is ignored (a 3-DOF device has none; a writer
/// of a Pose must still set Quaternion.w = 1 itself, since the .msg default is not on the wire); the frame_id is
/// not checked. A sample with a non-finite position or a nanosec >= 10^9 is dropped (counted).
///
/// Stamps: builtin_interfaces/Time {int32 sec; uint32 nanosec} from a time in s, rounded to the nearest ns (a
/// half-way value away from zero), the carry into sec included; a negative, non-finite or too large (sec beyond
/// int32) time has no stamp, and a publish with it is refused.
///
/// Real-time contract: construction validates (common::ValidationError) and creates every entity (common::Error
/// when Cyclone refuses); the Publish* and TakeDevicePose calls are noexcept, never block, and after the first take
/// (which allocates the reader's loan buffer) allocate nothing, Cyclone included: the samples are preallocated, the
/// frame_id strings stored once and lent to the sample (the writer never takes ownership), and each writer registers
/// its keyless instance at construction and holds it, so a write neither creates Cyclone's instance entry nor hands
/// it to the garbage collector (two mallocs per write otherwise). docs/performance.md has the tick's cost.
/// One thread uses a Ros2Topics at a time (the counters are plain integers).
///
/// Participant: its own, on `domain_id`, sharing the process's domain with the endpoints of teleop_dds/endpoint.h
/// (teleop_dds/internal/domain_reference.h): the configuration is CYCLONEDDS_URI when that is set (non-empty),
/// otherwise the embedded loopback-only one (teleop_dds/loopback_config.h).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "teleop/messages.h"
#include "teleop/ros2_names.h"
#include "teleop_dds/config_source.h"

namespace nanoteleop::teleop_dds {

/// builtin_interfaces/msg/Time.
struct Ros2Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  ///< [0, 10^9)
};

/// The stamp of `time_s` (see "Stamps" above); nullopt for a negative, non-finite or too large time.
std::optional<Ros2Stamp> ToRos2Stamp(double time_s) noexcept;
/// sec + nanosec·10^-9, s.
double Ros2StampSeconds(const Ros2Stamp& stamp) noexcept;

enum class Ros2QosProfile { kSensorData, kDefault };
/// "sensor_data" | "default".
std::string_view Ros2QosProfileName(Ros2QosProfile profile) noexcept;

/// The streams of the table above.
enum class Ros2Stream { kTipWrench, kHandleWrench, kTipPosition, kTipGap, kDevicePose };
/// "tip_wrench" | "handle_wrench" | "tip_position" | "tip_gap" | "device_pose".
std::string_view Ros2StreamName(Ros2Stream stream) noexcept;
/// The stream's QoS profile (table above).
Ros2QosProfile Ros2StreamQos(Ros2Stream stream) noexcept;
/// The stream's ROS 2 type name, "geometry_msgs/msg/WrenchStamped".
std::string_view Ros2StreamTypeName(Ros2Stream stream) noexcept;

struct Ros2TopicParams {
  /// The session's DDS domain (ROS_DOMAIN_ID of the ROS 2 side), <= 232 (the largest id whose RTPS ports fit).
  std::uint32_t domain_id = 0;
  teleop::Ros2TopicNames topics;
  /// header.frame_id of the handle wrench: "master_base", or the base frame a ROS 2 device driver expects
  /// (teleop/ros2_device_params.h); not empty.
  std::string handle_wrench_frame_id = "master_base";

  static constexpr std::uint32_t kMaxDomainId = 232;
  /// Throws common::ValidationError naming the field (`Ros2TopicParams.domain_id (300) must be <= 232`, or the
  /// topic name's rule from teleop::Ros2TopicNames).
  void ValidateOrThrow() const;
};

/// The newest device pose taken.
struct Ros2DevicePose {
  double stamp_s = 0.0;        ///< header.stamp, s (the driver's clock)
  teleop::WireVector3 p_MH{};  ///< m, in M
};

struct Ros2Counters {
  std::uint64_t published = 0;       ///< samples written, every out stream
  std::uint64_t refused = 0;         ///< publishes refused: no stamp for the time, or Cyclone refused the write
  std::uint64_t poses_taken = 0;     ///< device poses returned by TakeDevicePose
  std::uint64_t poses_dropped = 0;   ///< device poses received and dropped (non-finite position, bad nanosec)
};

class Ros2Topics {
 public:
  /// Validates `params` and creates the participant, the topics, the four writers and the reader. Throws
  /// common::ValidationError for bad params, common::Error naming the entity when Cyclone refuses one.
  explicit Ros2Topics(const Ros2TopicParams& params);
  ~Ros2Topics();
  Ros2Topics(const Ros2Topics&) = delete;
  Ros2Topics& operator=(const Ros2Topics&) = delete;

  /// Each writes one sample stamped `time_s`; false (counted as refused) when the time has no stamp or the write
  /// fails.
  bool PublishTipWrench(double time_s, const teleop::WireVector3& f_T_S) noexcept;
  bool PublishHandleWrench(double time_s, const teleop::WireVector3& f_A_M) noexcept;
  bool PublishTipPosition(double time_s, const teleop::WireVector3& p_ST) noexcept;
  bool PublishTipGap(double time_s, double gap_m) noexcept;

  /// Takes every device pose that has arrived and writes the newest valid one to `*out`; false (leaving `*out`
  /// untouched) when none arrived.
  bool TakeDevicePose(Ros2DevicePose* out) noexcept;

  /// Remote readers (out streams) or writers (device_pose) currently matched; -1 if Cyclone cannot say.
  int MatchedPeers(Ros2Stream stream) const noexcept;
  const Ros2Counters& counters() const noexcept;
  /// Where the participant's configuration came from.
  ConfigSource config_source() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nanoteleop::teleop_dds
