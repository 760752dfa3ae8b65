#pragma once
/// The `ros2` device of a live session (docs/live.md "Devices"): any ROS 2 haptic-device driver that publishes its
/// handle pose as geometry_msgs/msg/PoseStamped and renders the geometry_msgs/msg/WrenchStamped it subscribes to,
/// behind teleop::HapticDriver (teleop/haptic_driver.h). It runs on the ROS 2 side of the DDS transport
/// (teleop_dds/ros2_topics.h: the wire rules, QoS and topics, the pose on `device_pose`, the wrench on
/// `handle_wrench`), which it owns: a session with this device publishes its tip streams through topics(), so the
/// process has one ROS 2 participant and one writer per topic.
///
/// Read: takes every pose that arrived (non-blocking) and reports the newest —
///   kOk            a new pose: p_MH its position (m, in M), v_MH the backward difference over the poses' header
///                  stamps through a first-order low-pass (teleop/stamped_velocity.h, velocity_cutoff_hz);
///   kStale         nothing new since the previous Read (the previous reading repeated);
///   kDisconnected  no pose yet, or none for timeout_s of the steady clock since the last one arrived (v_MH = 0).
/// time_s is the steady clock (CLOCK_MONOTONIC, s) when the newest pose was taken. PoseStamped carries no buttons:
/// the primary (dead-man) button counts as held from the first pose until the device reads disconnected, so the
/// driver releases it by stopping its pose stream (a dead-man switch of the device itself belongs to its driver).
/// WriteForce: publishes force_sign·f_M with |f_M| clamped to limits.peak_force (a non-finite force publishes 0), in
/// frame `frame_id`, stamped with the header stamp of the newest pose taken (the driver sees which pose the force
/// answers); before the first pose it publishes nothing.
///
/// Real-time contract: construction validates and creates every entity (common::ValidationError, common::Error); Read
/// and WriteForce are noexcept, never block and, after the first Read (which allocates the reader's loan buffer),
/// never allocate (teleop_dds/ros2_topics.h). One thread uses the device.

#include <string_view>

#include <Eigen/Core>

#include "teleop/haptic_driver.h"
#include "teleop/ros2_device_params.h"
#include "teleop/stamped_velocity.h"
#include "teleop_dds/ros2_topics.h"

namespace nanoteleop::teleop_dds {

class Ros2Device final : public teleop::HapticDriver {
 public:
  /// `topics`: the domain and the topic names (its handle_wrench_frame_id is replaced by device.frame_id).
  /// Throws common::ValidationError naming the field, common::Error when Cyclone refuses an entity.
  Ros2Device(const Ros2TopicParams& topics, const teleop::Ros2DeviceParams& device);

  std::string_view name() const noexcept override { return "ros2"; }
  const teleop::HapticDeviceLimits& limits() const noexcept override { return params_.limits; }
  bool renders_force() const noexcept override { return true; }
  /// ReadAt on the steady clock.
  teleop::HapticDriverStatus Read(teleop::HapticDriverReading& reading) noexcept override;
  void WriteForce(const Eigen::Vector3d& f_M) noexcept override;

  /// Read at the steady-clock time `now_s` (s, never earlier than the previous call's).
  teleop::HapticDriverStatus ReadAt(double now_s, teleop::HapticDriverReading& reading) noexcept;

  /// The ROS 2 side this device runs on: the session publishes the tip streams here.
  Ros2Topics& topics() noexcept { return topics_; }

 private:
  teleop::Ros2DeviceParams params_;
  Ros2Topics topics_;
  teleop::StampedVelocityEstimator velocity_;
  teleop::HapticDriverReading reading_;
  bool has_pose_ = false;
  double pose_stamp_s_ = 0.0;  // the driver's header stamp of the newest pose
};

}  // namespace nanoteleop::teleop_dds
