#pragma once
/// Scripted operator intentions: where the operator wants the handle, x_intent(t), in the master base frame M.
///
/// A script is a sequence of segments, each a minimum-jerk move (Flash & Hogan 1985 [L]) from the end of the
/// previous segment to a target over a duration D:
///   x(t) = x0 + (x1 − x0)·s(τ),  τ = (t − t0)/D ∈ [0, 1],  s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,
///   ẋ = (x1 − x0)·(30τ² − 60τ³ + 30τ⁴)/D,   ẍ = (x1 − x0)·(60τ − 180τ² + 120τ³)/D²,
/// so position, velocity and acceleration are continuous across segments (zero velocity and acceleration at every
/// segment boundary). Segment kinds:
///   Approach(target, D), Retract(target, D): a move to `target` (m, in M);
///   Hold(D): stay;
///   Press(contact, target_force, felt_stiffness, D, direction): a move to contact + direction·F/K, i.e. beyond the
///     contact point by the penetration that a felt contact stiffness K (N/m, e.g. α_f·α_p·k_c) needs for the target
///     force F (N); direction (unit, default −z: toward the sample). `intended_force` ramps 0 → F along s(τ);
///   FollowPath(waypoints, durations): one move per waypoint;
///   FollowSamples(times, positions): a sampled trajectory (a recorded device log, a user's script), from the
///     previous end through every sample, as a cubic Hermite spline: on [t_i, t_i+1] with h = t_i+1 − t_i, s = (t − t_i)/h,
///       x = h00(s)·x_i + h10(s)·h·m_i + h01(s)·x_i+1 + h11(s)·h·m_i+1   (h00 = 2s³ − 3s² + 1, h10 = s³ − 2s² + s,
///       h01 = −2s³ + 3s², h11 = s³ − s²), with the three-point tangents of non-uniform samples
///       m_i = (h_i−1·d_i + h_i·d_i−1)/(h_i−1 + h_i), d_i = (x_i+1 − x_i)/h_i (exact for a quadratic), and the
///       one-sided d_0, d_N−1 at the ends. Position and velocity are continuous at every sample (acceleration is
///       piecewise linear, continuous within an interval); a quadratic trajectory is reproduced exactly away from
///       the two end intervals. `intended_force` is 0.
/// Before t = 0 the start position is returned; after the end, the last target (finished = true).
/// Units: m, m/s, m/s², s, N. Built once (allocates, validates: throws common::ValidationError); `Sample` is
/// noexcept and allocation-free (binary search over segment start times).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace nanoteleop::teleop {

enum class IntentionSegmentKind : std::uint8_t { kApproach = 0, kHold, kPress, kRetract, kPath, kSampled };

struct IntentionSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< x_intent, m, in M.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< m/s.
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< m/s².
  double intended_force = 0.0;  ///< N: ramps to F along a Press, kept by Hold, ramps back to 0 on other moves.
  int segment = -1;             ///< Index of the active segment (−1 before the start).
  IntentionSegmentKind kind = IntentionSegmentKind::kHold;
  bool finished = false;        ///< t ≥ total duration.
};

/// s(τ), s'(τ), s''(τ) of the minimum-jerk profile for τ ∈ [0, 1] (clamped outside).
struct MinimumJerkProfile {
  double s = 0.0, ds = 0.0, dds = 0.0;
};
MinimumJerkProfile CalcMinimumJerk(double tau) noexcept;

class IntentionScript {
 public:
  explicit IntentionScript(const Eigen::Vector3d& start_position);

  IntentionScript& Approach(const Eigen::Vector3d& target, double duration);
  IntentionScript& Hold(double duration);
  IntentionScript& Press(const Eigen::Vector3d& contact, double target_force, double felt_stiffness,
                         double duration, const Eigen::Vector3d& direction = -Eigen::Vector3d::UnitZ());
  IntentionScript& Retract(const Eigen::Vector3d& target, double duration);
  IntentionScript& FollowPath(const std::vector<Eigen::Vector3d>& waypoints, const std::vector<double>& durations);
  /// `times` (s, relative to the segment start: the first 0, strictly increasing, at least two) and `positions`
  /// (m, in M, as many; the first must equal the script's end so far, within 1e-12 m). Throws ValidationError
  /// naming the sample.
  IntentionScript& FollowSamples(const std::vector<double>& times, const std::vector<Eigen::Vector3d>& positions);

  /// The intention at time t (s). noexcept, no allocation.
  IntentionSample Sample(double time) const noexcept;

  double duration() const { return segments_.empty() ? 0.0 : segments_.back().start_time + segments_.back().duration; }
  int segment_count() const { return static_cast<int>(segments_.size()); }
  const Eigen::Vector3d& end_position() const { return end_; }

 private:
  struct Segment {
    IntentionSegmentKind kind;
    double start_time;
    double duration;
    Eigen::Vector3d from;
    Eigen::Vector3d to;
    double force_from;
    double force_to;
    std::size_t first_sample = 0;  // kSampled: its samples in samples_
    std::size_t sample_count = 0;
  };
  struct TrajectorySample {
    double time;              // s, absolute script time
    Eigen::Vector3d position;  // m
    Eigen::Vector3d tangent;   // m/s
  };
  void SampleTrajectory(const Segment& seg, double time, IntentionSample* out) const noexcept;
  IntentionScript& AddMove(IntentionSegmentKind kind, const Eigen::Vector3d& target, double duration,
                           double force_to);

  Eigen::Vector3d start_;
  Eigen::Vector3d end_;
  double end_force_ = 0.0;
  std::vector<Segment> segments_;
  std::vector<double> start_times_;
  std::vector<TrajectorySample> samples_;
  std::vector<double> sample_times_;  // samples_[i].time, for the binary search
};

}  // namespace nanoteleop::teleop
