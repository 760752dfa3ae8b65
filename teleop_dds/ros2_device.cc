#include "teleop_dds/ros2_device.h"

#include <cmath>
#include <ctime>

namespace nanoteleop::teleop_dds {
namespace {

Ros2TopicParams WithFrame(Ros2TopicParams topics, const teleop::Ros2DeviceParams& device) {
  device.ValidateOrThrow();
  topics.handle_wrench_frame_id = device.frame_id;
  return topics;
}

double SteadySeconds() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

Ros2Device::Ros2Device(const Ros2TopicParams& topics, const teleop::Ros2DeviceParams& device)
    : params_(device), topics_(WithFrame(topics, device)), velocity_(device.velocity_cutoff_hz) {}

teleop::HapticDriverStatus Ros2Device::ReadAt(double now_s, teleop::HapticDriverReading& reading) noexcept {
  Ros2DevicePose pose;
  teleop::HapticDriverStatus status = teleop::HapticDriverStatus::kStale;
  if (topics_.TakeDevicePose(&pose)) {
    has_pose_ = true;
    pose_stamp_s_ = pose.stamp_s;
    reading_.time_s = now_s;
    reading_.p_MH = Eigen::Vector3d(pose.p_MH[0], pose.p_MH[1], pose.p_MH[2]);
    reading_.v_MH = velocity_.Update(pose.stamp_s, reading_.p_MH);
    reading_.buttons = teleop::kButtonPrimary;  // held while the driver publishes (PoseStamped has no buttons)
    status = teleop::HapticDriverStatus::kOk;
  } else if (!has_pose_ || now_s - reading_.time_s > params_.timeout_s) {
    reading_.v_MH.setZero();
    reading_.buttons = 0;
    velocity_.Reset();  // a driver that comes back starts a new history
    status = teleop::HapticDriverStatus::kDisconnected;
  }
  reading = reading_;
  return status;
}

teleop::HapticDriverStatus Ros2Device::Read(teleop::HapticDriverReading& reading) noexcept {
  return ReadAt(SteadySeconds(), reading);
}

void Ros2Device::WriteForce(const Eigen::Vector3d& f_M) noexcept {
  if (!has_pose_) return;
  Eigen::Vector3d f = f_M.allFinite() ? f_M : Eigen::Vector3d::Zero();
  const double norm = f.norm();
  if (norm > params_.limits.peak_force) f *= params_.limits.peak_force / norm;
  f *= params_.force_sign;
  topics_.PublishHandleWrench(pose_stamp_s_, {f.x(), f.y(), f.z()});
}

}  // namespace nanoteleop::teleop_dds
