#pragma once
/// A live operator intention (docs/live.md): where a person at the keyboard wants the simulated hand, x_intent in the
/// master base frame M, fed to the operator model (teleop/human_operator.h) tick by tick in place of a script
/// (teleop/intention.h). Commands arrive between ticks; `Step` advances the intention by one tick.
///
/// The intention x moves toward a goal g at a bounded speed v of the current motion:
///   x_{n+1} = x_n + (g − x_n)·min(1, v·T/|g − x_n|),   ẋ = (x_{n+1} − x_n)/T,   ẍ = 0,
/// so it arrives exactly and never overshoots; the operator model's voluntary filter H_v (5 Hz, §9.2 of
/// docs/models.md) rounds the corners, so the handle follows as a hand would.
/// Commands (Δ, g and the workspace in M, m):
///   Move(Δ)    g ← g + Δ at `move_speed` (a key's step);
///   Push(Δ)    g ← g + Δ at `push_speed` (slow, at the current height: pushing a particle along a path);
///   Press()    g moves toward the sample (−z) at `press_speed` until the felt force at the hand reaches
///              `press_force` upward (f_z ≥ F: the rendered repulsion, z away from the sample, so a contact pushes
///              the hand up), then holds there; `intended_force` reads F while pressing or holding a press;
///   Release()  ends a press: g ← x + lift_distance·ẑ at `move_speed`;
///   Hold()     g ← x (stop where the hand is);
///   Recentre() g ← the start position at `move_speed`.
/// g is clamped to `workspace` (the device's). Sign: z away from the sample; forces N, positions m, speeds m/s.
/// Real time: construction validates (common::ValidationError naming live_intention.<field>); the commands and
/// `Step` are noexcept and allocate nothing.

#include <Eigen/Core>

#include "scaling/workspace_box.h"
#include "teleop/intention.h"

namespace nanoteleop::teleop {

struct LiveIntentionParams {
  double move_speed = 20e-3;     ///< m/s, > 0: a key's step of 0.5 mm takes 25 ms
  double push_speed = 2e-3;      ///< m/s, > 0
  double press_speed = 1e-3;     ///< m/s, > 0: 1 nm/s at the tip with α_p = 1e-6
  double press_force = 0.5;      ///< N, > 0: the felt force a press stops at
  double lift_distance = 2e-3;   ///< m, > 0: how far a release lifts the hand
  scaling::WorkspaceBox workspace{};  ///< m, where g may go (the device's workspace)

  /// Messages read "live_intention.press_speed (0 m/s) must be > 0".
  void ValidateOrThrow() const;
};

/// What the intention is doing.
enum class LiveIntentionMode : int { kHold = 0, kMove = 1, kPush = 2, kPress = 3 };

class LiveIntention {
 public:
  /// At rest at `start` (m, in M; inside the workspace), stepping `time_step` (s, > 0) per tick. Throws
  /// common::ValidationError.
  LiveIntention(const LiveIntentionParams& params, const Eigen::Vector3d& start, double time_step);

  void Move(const Eigen::Vector3d& delta) noexcept;
  void Push(const Eigen::Vector3d& delta) noexcept;
  void Press() noexcept;
  void Release() noexcept;
  void Hold() noexcept;
  void Recentre() noexcept;

  /// One tick: advances x toward g (a press first compares `felt_force_z` (N, the force rendered on the hand this
  /// tick, +z up) with press_force) and returns the intention of the next tick. noexcept, no allocation.
  const IntentionSample& Step(double felt_force_z) noexcept;

  const IntentionSample& sample() const noexcept { return sample_; }
  const Eigen::Vector3d& goal() const noexcept { return goal_; }
  LiveIntentionMode mode() const noexcept { return mode_; }
  const LiveIntentionParams& params() const noexcept { return params_; }

 private:
  void SetGoal(const Eigen::Vector3d& goal, LiveIntentionMode mode) noexcept;

  LiveIntentionParams params_;
  double time_step_;
  Eigen::Vector3d start_;
  Eigen::Vector3d goal_;
  LiveIntentionMode mode_ = LiveIntentionMode::kHold;
  bool press_holding_ = false;  // a press reached its force and holds
  IntentionSample sample_{};
};

}  // namespace nanoteleop::teleop
