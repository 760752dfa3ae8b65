#pragma once
/// The run's own transparency: how the force the hand is given agrees with the scaled environment force, per axis,
/// over the ticks a session counts (SessionSummary::transparency: clutch engaged, the tip in contact, on a neck or
/// pushing a particle).
///
/// Per axis, with x(k) = α_f·f_T_S(k) the scaled true tip force and y(k) = f_A_M(k) the master actuator force
/// applied to the handle in the same tick (both N, AFM sign convention of teleop/controller.h: an ideal scaled
/// teleoperator gives y = x), over the N counted ticks:
///   gain                 g = Σxy/Σx²                        least-squares slope of y ≈ g·x through the origin;
///   normalized rms error e = √(Σ(y − x)²/Σx²)               the rms error relative to the rms scaled force;
///   correlation          r = Σ(x − x̄)(y − ȳ)/√(Σ(x − x̄)²·Σ(y − ȳ)²)   Pearson's r.
/// All three are dimensionless; ideal transparency gives g = 1, e = 0, r = 1, a force scale wrong by a factor c
/// gives g = c, e = |c − 1|, r = 1. Each is NaN when it is undefined: g and e when Σx² = 0 (no scaled force on the
/// axis, or N = 0), r when x or y is constant over the ticks (or N < 2).
/// Numerics: Σxy, Σx², Σ(y − x)² are plain sums (no cancellation); the centred sums of r are accumulated with
/// Welford's update (Welford 1962; Pébay 2008 for the co-moment), so r does not lose digits to large means.
/// Real time: `Add` is noexcept, allocates nothing and keeps a fixed-size state.

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace nanoteleop::session {

/// The three numbers of the file comment for one axis.
struct ForceTransparency {
  double gain = std::numeric_limits<double>::quiet_NaN();
  double normalized_rms_error = std::numeric_limits<double>::quiet_NaN();
  double correlation = std::numeric_limits<double>::quiet_NaN();
};

/// The running sums, per axis, of the scaled environment force x and the felt force y.
class ForceTransparencyAccumulator {
 public:
  /// One counted tick: x = α_f∘f_T_S, y = f_A_M, N per axis.
  void Add(const Eigen::Vector3d& scaled_environment_force, const Eigen::Vector3d& felt_force) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  /// The file comment's g, e, r per axis (x, y, z) of the ticks added so far.
  std::array<ForceTransparency, 3> Result() const noexcept;

 private:
  std::uint64_t count_ = 0;
  Eigen::Vector3d sum_xy_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_xx_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_error_sq_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_y_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centred_xx_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centred_yy_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centred_xy_ = Eigen::Vector3d::Zero();
};

}  // namespace nanoteleop::session
