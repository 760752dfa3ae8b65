#include "session/force_transparency.h"

#include <cmath>

namespace nanoteleop::session {

void ForceTransparencyAccumulator::Add(const Eigen::Vector3d& x, const Eigen::Vector3d& y) noexcept {
  ++count_;
  sum_xy_ += x.cwiseProduct(y);
  sum_xx_ += x.cwiseAbs2();
  sum_error_sq_ += (y - x).cwiseAbs2();
  // Welford: the deviation from the old mean times the deviation from the new one.
  const Eigen::Vector3d dx = x - mean_x_;
  const Eigen::Vector3d dy = y - mean_y_;
  const double n = static_cast<double>(count_);
  mean_x_ += dx / n;
  mean_y_ += dy / n;
  centred_xx_ += dx.cwiseProduct(x - mean_x_);
  centred_yy_ += dy.cwiseProduct(y - mean_y_);
  centred_xy_ += dx.cwiseProduct(y - mean_y_);
}

std::array<ForceTransparency, 3> ForceTransparencyAccumulator::Result() const noexcept {
  std::array<ForceTransparency, 3> result{};
  for (int axis = 0; axis < 3; ++axis) {
    ForceTransparency& t = result[static_cast<std::size_t>(axis)];
    if (sum_xx_[axis] > 0.0) {
      t.gain = sum_xy_[axis] / sum_xx_[axis];
      t.normalized_rms_error = std::sqrt(sum_error_sq_[axis] / sum_xx_[axis]);
    }
    const double variance_product = centred_xx_[axis] * centred_yy_[axis];
    if (count_ >= 2 && variance_product > 0.0) t.correlation = centred_xy_[axis] / std::sqrt(variance_product);
  }
  return result;
}

}  // namespace nanoteleop::session
