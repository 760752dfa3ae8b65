#include "teleop/stamped_velocity.h"

#include <cmath>

#include "common/physical_constants.h"

namespace nanoteleop::teleop {

const Eigen::Vector3d& StampedVelocityEstimator::Update(double stamp_s, const Eigen::Vector3d& p) noexcept {
  if (has_previous_ && stamp_s > previous_stamp_s_) {
    const double dt = stamp_s - previous_stamp_s_;
    const double gain = -std::expm1(-2.0 * common::kPi * cutoff_hz_ * dt);
    velocity_ += gain * ((p - previous_p_) / dt - velocity_);
  }
  has_previous_ = true;
  previous_stamp_s_ = stamp_s;
  previous_p_ = p;
  return velocity_;
}

}  // namespace nanoteleop::teleop
