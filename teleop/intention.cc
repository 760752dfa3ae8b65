#include "teleop/intention.h"

#include <algorithm>
#include <string>

#include "common/validation.h"

namespace nanoteleop::teleop {

MinimumJerkProfile CalcMinimumJerk(double tau) noexcept {
  const double t = std::clamp(tau, 0.0, 1.0);
  const double t2 = t * t;
  MinimumJerkProfile p;
  p.s = t2 * t * (10.0 + t * (-15.0 + 6.0 * t));
  p.ds = t2 * (30.0 + t * (-60.0 + 30.0 * t));
  p.dds = t * (60.0 + t * (-180.0 + 120.0 * t));
  return p;
}

IntentionScript::IntentionScript(const Eigen::Vector3d& start_position)
    : start_(start_position), end_(start_position) {
  const common::Validator v("intention");
  v.Finite("start_position.x", start_position.x(), "m");
  v.Finite("start_position.y", start_position.y(), "m");
  v.Finite("start_position.z", start_position.z(), "m");
}

IntentionScript& IntentionScript::AddMove(IntentionSegmentKind kind, const Eigen::Vector3d& target,
                                          double duration, double force_to) {
  const common::Validator v("intention");
  v.Positive("duration", duration, "s");
  v.Finite("target.x", target.x(), "m");
  v.Finite("target.y", target.y(), "m");
  v.Finite("target.z", target.z(), "m");
  Segment segment{kind, this->duration(), duration, end_, target, end_force_, force_to};
  segments_.push_back(segment);
  start_times_.push_back(segment.start_time);
  end_ = target;
  end_force_ = force_to;
  return *this;
}

IntentionScript& IntentionScript::Approach(const Eigen::Vector3d& target, double duration) {
  return AddMove(IntentionSegmentKind::kApproach, target, duration, 0.0);
}

IntentionScript& IntentionScript::Hold(double duration) {
  return AddMove(IntentionSegmentKind::kHold, end_, duration, end_force_);
}

IntentionScript& IntentionScript::Press(const Eigen::Vector3d& contact, double target_force, double felt_stiffness,
                                        double duration, const Eigen::Vector3d& direction) {
  const common::Validator v("intention.press");
  v.NonNegative("target_force", target_force, "N");
  v.Positive("felt_stiffness", felt_stiffness, "N/m");
  const double norm = direction.norm();
  v.Require(direction.allFinite() && norm > 0.0, "direction.norm", norm, "", "finite and > 0");
  return AddMove(IntentionSegmentKind::kPress, contact + direction / norm * (target_force / felt_stiffness),
                 duration, target_force);
}

IntentionScript& IntentionScript::Retract(const Eigen::Vector3d& target, double duration) {
  return AddMove(IntentionSegmentKind::kRetract, target, duration, 0.0);
}

IntentionScript& IntentionScript::FollowPath(const std::vector<Eigen::Vector3d>& waypoints,
                                             const std::vector<double>& durations) {
  common::Validator("intention.path")
      .Require(waypoints.size() == durations.size() && !waypoints.empty(), "durations.size",
               static_cast<double>(durations.size()), "",
               "equal to waypoints.size (" + std::to_string(waypoints.size()) + ") and > 0");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    AddMove(IntentionSegmentKind::kPath, waypoints[i], durations[i], 0.0);
  }
  return *this;
}

IntentionScript& IntentionScript::FollowSamples(const std::vector<double>& times,
                                                const std::vector<Eigen::Vector3d>& positions) {
  const common::Validator v("intention.samples");
  v.Require(times.size() == positions.size() && times.size() >= 2, "times.size", static_cast<double>(times.size()),
            "", "equal to positions.size (" + std::to_string(positions.size()) + ") and >= 2");
  v.Require(times[0] == 0.0, "times[0]", times[0], "s", "== 0 (relative to the segment start)");
  static constexpr const char* kAxes[] = {".x", ".y", ".z"};
  for (std::size_t i = 0; i < times.size(); ++i) {
    std::string at = "[";
    at += std::to_string(i);
    at += ']';
    v.Finite("times" + at, times[i], "s");
    if (i > 0) v.Require(times[i] > times[i - 1], "times" + at, times[i], "s", "> the previous time (increasing)");
    for (int axis = 0; axis < 3; ++axis) {
      std::string field = "positions" + at;
      field += kAxes[axis];
      v.Finite(field, positions[i][axis], "m");
    }
  }
  const double gap = (positions[0] - end_).norm();
  v.Require(gap <= 1e-12, "positions[0] − end", gap, "m", "<= 1e-12 (the trajectory starts where the script is)");

  const std::size_t n = times.size();
  const double start = duration();
  const std::size_t first = samples_.size();
  const auto slope = [&](std::size_t i) { return Eigen::Vector3d((positions[i + 1] - positions[i]) / (times[i + 1] - times[i])); };
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d tangent;
    if (i == 0) {
      tangent = slope(0);
    } else if (i + 1 == n) {
      tangent = slope(n - 2);
    } else {
      const double h_before = times[i] - times[i - 1], h_after = times[i + 1] - times[i];
      tangent = (h_before * slope(i) + h_after * slope(i - 1)) / (h_before + h_after);
    }
    samples_.push_back({start + times[i], positions[i], tangent});
    sample_times_.push_back(start + times[i]);
  }
  Segment segment{IntentionSegmentKind::kSampled, start, times.back(), end_, positions.back(), end_force_, 0.0};
  segment.first_sample = first;
  segment.sample_count = n;
  segments_.push_back(segment);
  start_times_.push_back(start);
  end_ = positions.back();
  end_force_ = 0.0;
  return *this;
}

void IntentionScript::SampleTrajectory(const Segment& seg, double time, IntentionSample* out) const noexcept {
  const auto begin = sample_times_.begin() + static_cast<std::ptrdiff_t>(seg.first_sample);
  const auto end = begin + static_cast<std::ptrdiff_t>(seg.sample_count);
  // The interval [t_i, t_i+1] holding `time` (the last one for time at the segment's end).
  const auto after = std::upper_bound(begin + 1, end - 1, time);
  const std::size_t i = static_cast<std::size_t>(after - sample_times_.begin()) - 1;
  const TrajectorySample& a = samples_[i];
  const TrajectorySample& b = samples_[i + 1];
  const double h = b.time - a.time;
  const double s = std::clamp((time - a.time) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  out->position = (2.0 * s3 - 3.0 * s2 + 1.0) * a.position + (s3 - 2.0 * s2 + s) * h * a.tangent +
                  (-2.0 * s3 + 3.0 * s2) * b.position + (s3 - s2) * h * b.tangent;
  out->velocity = ((6.0 * s2 - 6.0 * s) * a.position + (3.0 * s2 - 4.0 * s + 1.0) * h * a.tangent +
                   (-6.0 * s2 + 6.0 * s) * b.position + (3.0 * s2 - 2.0 * s) * h * b.tangent) /
                  h;
  out->acceleration = ((12.0 * s - 6.0) * a.position + (6.0 * s - 4.0) * h * a.tangent +
                       (-12.0 * s + 6.0) * b.position + (6.0 * s - 2.0) * h * b.tangent) /
                      (h * h);
  out->intended_force = 0.0;
}

IntentionSample IntentionScript::Sample(double time) const noexcept {
  IntentionSample out;
  if (segments_.empty() || !(time >= 0.0)) {  // before the start (or NaN): the start position
    out.position = start_;
    out.finished = segments_.empty();
    return out;
  }
  const auto it = std::upper_bound(start_times_.begin(), start_times_.end(), time);
  const auto index = static_cast<std::size_t>(it - start_times_.begin()) - 1;
  const Segment& seg = segments_[index];
  out.segment = static_cast<int>(index);
  out.kind = seg.kind;
  const double tau = (time - seg.start_time) / seg.duration;
  if (seg.kind == IntentionSegmentKind::kSampled && tau < 1.0) {
    SampleTrajectory(seg, time, &out);
    return out;
  }
  if (tau >= 1.0) {
    out.position = seg.to;
    out.intended_force = seg.force_to;
    out.finished = index + 1 == segments_.size();
    return out;
  }
  const MinimumJerkProfile p = CalcMinimumJerk(tau);
  const Eigen::Vector3d delta = seg.to - seg.from;
  out.position = seg.from + delta * p.s;
  out.velocity = delta * (p.ds / seg.duration);
  out.acceleration = delta * (p.dds / (seg.duration * seg.duration));
  out.intended_force = seg.force_from + (seg.force_to - seg.force_from) * p.s;
  return out;
}

}  // namespace nanoteleop::teleop
