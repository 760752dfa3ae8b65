#include "teleop/live_intention.h"

#include <algorithm>
#include <cmath>

#include "common/validation.h"

namespace nanoteleop::teleop {

void LiveIntentionParams::ValidateOrThrow() const {
  const common::Validator v("live_intention");
  v.Positive("move_speed", move_speed, "m/s");
  v.Positive("push_speed", push_speed, "m/s");
  v.Positive("press_speed", press_speed, "m/s");
  v.Positive("press_force", press_force, "N");
  v.Positive("lift_distance", lift_distance, "m");
  workspace.ValidateOrThrow("live_intention.workspace");
}

LiveIntention::LiveIntention(const LiveIntentionParams& params, const Eigen::Vector3d& start, double time_step)
    : params_((params.ValidateOrThrow(), params)), time_step_(time_step), start_(start), goal_(start) {
  const common::Validator v("live_intention");
  v.Positive("time_step", time_step, "s");
  for (int axis = 0; axis < 3; ++axis) {
    static constexpr const char* kStart[] = {"start.x", "start.y", "start.z"};
    v.InClosedRange(kStart[axis], start[axis], "m", params.workspace.lower[axis], params.workspace.upper[axis]);
  }
  sample_.position = start;
}

void LiveIntention::SetGoal(const Eigen::Vector3d& goal, LiveIntentionMode mode) noexcept {
  if (!goal.allFinite()) return;
  goal_ = goal;
  params_.workspace.Clamp(&goal_);
  mode_ = mode;
  press_holding_ = false;
}

void LiveIntention::Move(const Eigen::Vector3d& delta) noexcept { SetGoal(goal_ + delta, LiveIntentionMode::kMove); }
void LiveIntention::Push(const Eigen::Vector3d& delta) noexcept { SetGoal(goal_ + delta, LiveIntentionMode::kPush); }

void LiveIntention::Press() noexcept {
  Eigen::Vector3d bottom = sample_.position;
  bottom.z() = params_.workspace.lower.z();
  SetGoal(bottom, LiveIntentionMode::kPress);
}

void LiveIntention::Release() noexcept {
  SetGoal(sample_.position + params_.lift_distance * Eigen::Vector3d::UnitZ(), LiveIntentionMode::kMove);
}

void LiveIntention::Hold() noexcept { SetGoal(sample_.position, LiveIntentionMode::kHold); }
void LiveIntention::Recentre() noexcept { SetGoal(start_, LiveIntentionMode::kMove); }

const IntentionSample& LiveIntention::Step(double felt_force_z) noexcept {
  if (mode_ == LiveIntentionMode::kPress && !press_holding_ && felt_force_z >= params_.press_force) {
    goal_ = sample_.position;  // the press force is reached: hold here
    press_holding_ = true;
  }
  double speed = params_.move_speed;
  if (mode_ == LiveIntentionMode::kPush) speed = params_.push_speed;
  if (mode_ == LiveIntentionMode::kPress) speed = params_.press_speed;
  const Eigen::Vector3d to_goal = goal_ - sample_.position;
  const double distance = to_goal.norm();
  const double reach = speed * time_step_;
  const Eigen::Vector3d step = distance <= reach ? to_goal : Eigen::Vector3d(to_goal * (reach / distance));
  sample_.position = distance <= reach ? goal_ : Eigen::Vector3d(sample_.position + step);
  sample_.velocity = step / time_step_;
  sample_.acceleration.setZero();
  sample_.intended_force = mode_ == LiveIntentionMode::kPress ? params_.press_force : 0.0;
  sample_.kind = mode_ == LiveIntentionMode::kPress ? IntentionSegmentKind::kPress : IntentionSegmentKind::kHold;
  sample_.segment = -1;
  sample_.finished = false;
  return sample_;
}

}  // namespace nanoteleop::teleop
