#pragma once
/// Velocity of a measured handle from stamped positions, for live drivers whose samples arrive at their own,
/// uneven times (teleop/haptic_driver.h): the backward difference over the stamps through a first-order low-pass
/// whose gain follows each interval (the step-invariant discretisation of 1/(s/ω_c + 1), as teleop/haptic_device.h
/// does at a fixed period):
///   v_raw = (p_k − p_{k−1})/(t_k − t_{k−1}),   v̂_k = v̂_{k−1} + a_k·(v_raw − v̂_{k−1}),   a_k = 1 − e^(−2π·f_c·(t_k − t_{k−1})).
/// A sample whose stamp is not later than the previous one (a repeated or reordered stamp, a reset clock) only
/// replaces the reference position and leaves v̂ as it was; the first sample gives v̂ = 0. Units: s, m, m/s, Hz.
/// `Update` is noexcept and allocates nothing.

#include <Eigen/Core>

namespace nanoteleop::teleop {

class StampedVelocityEstimator {
 public:
  /// `cutoff_hz` > 0 (the caller validates it).
  explicit StampedVelocityEstimator(double cutoff_hz) noexcept : cutoff_hz_(cutoff_hz) {}

  /// Takes the position `p` stamped `stamp_s` and returns the filtered velocity.
  const Eigen::Vector3d& Update(double stamp_s, const Eigen::Vector3d& p) noexcept;
  const Eigen::Vector3d& velocity() const noexcept { return velocity_; }
  /// Forgets the history: the next sample starts again from v̂ = 0.
  void Reset() noexcept { has_previous_ = false; velocity_.setZero(); }

 private:
  double cutoff_hz_;
  bool has_previous_ = false;
  double previous_stamp_s_ = 0.0;
  Eigen::Vector3d previous_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace nanoteleop::teleop
