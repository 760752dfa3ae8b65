#pragma once
/// The local force model of model-mediated teleoperation (docs/models.md §10.7): the slave fits, from its own sensed
/// tip force and stage position, a local linear model of the tip force per axis and sends it; the master renders
/// the model at the slave position it commands, at its own rate, so a delayed or slow link gives a locally stiff,
/// undelayed feel [Mitra & Niemeyer, "Model-mediated telemanipulation", IJRR 27 (2008)].
///
/// Model, per axis i (diagonal: an axis' force depends on that axis' position only):
///   f_i ≈ f_0,i + G_i·(p_i − p_0,i)
///   f   tip force f_T_S, N, AFM convention of teleop/controller.h: > 0 repulsive, z away from the sample
///   p   stage position p_ST in S, m (z away from the sample)
///   f_0 offset, N; G gradient ∂f/∂p, N/m; p_0 anchor, m.
/// Sign: pressing into a repulsive contact lowers p_z and raises f_z, so a contact gives G_z < 0 (the felt stiffness
/// is −G_z); the attractive branch before the jump-in gives G_z > 0 (a softening, negative stiffness).
///
/// Fit: exponentially forgotten least squares of f on p with an intercept [Ljung & Söderström, "Theory and Practice
/// of Recursive Identification" (1983), ch. 2], one sample (p, f) per update, old samples weighted λ^k,
/// λ = exp(−h/τ) (h the update period, τ the forgetting time constant). Kept as the weighted means and co-moments
/// (West, "Updating mean and variance estimates", CACM 22 (1979): numerically stable when the spread of p is far
/// below |p|):
///   W ← λ·W + 1;  p̄' = p̄ + (p − p̄)/W;  f̄' = f̄ + (f − f̄)/W;
///   C_pp ← λ·C_pp + (p − p̄)·(p − p̄');  C_pf ← λ·C_pf + (p − p̄)·(f − f̄')
/// The least-squares line passes through the weighted means: G = C_pf/C_pp, f_0 = f̄', p_0 = p̄'.
/// Bound: G is clamped to [−G_max, +G_max] per axis (LocalForceModelParams::max_gradient). A force sensed through a
/// lever of stiffness k_c in series with a sample of stiffness k_s > 0 presents −∂f/∂p = k_c·k_s/(k_c + k_s) < k_c, so
/// G ≥ −k_c; the softening side (the attractive branch, where ∂f/∂p = k_c·F'/(k_c − F') grows without bound as the
/// interaction gradient F' = ∂F/∂d approaches k_c at the jump-in) is clamped at the same magnitude: a linear model
/// cannot represent the jump (the next offset carries it), and a negative stiffness rendered at the master is active
/// (only the hand's stiffness holds it), so its magnitude is kept at the lever's.
/// Fallback: while the weighted spread √(C_pp/W) of an axis is below min_position_spread (the stage does not move),
/// the axis' G is held at its last fitted value and the model is anchored at the newest sample, f_0 = f, p_0 = p.
///
/// Validity: a quasi-static, locally linear force–position relation over the forgetting window (τ); the jump-in and
/// the pull-off are discontinuities the model carries only through its offset, one update late.
/// Real time: `Update` and `Model` are noexcept and allocate nothing; the state is a plain struct the caller owns.

#include <string_view>

#include <Eigen/Core>

namespace nanoteleop::teleop {

/// What the master's controller reads as the tip force f_T_S (scenario key controller.force_feedback).
enum class ForceFeedbackSource {
  kMeasured,    ///< the received SlaveFeedback::f_T_S, as sensed (delayed by the link)
  kLocalModel,  ///< the received local model evaluated at the commanded slave position, every master tick
};

/// "measured" | "local_model".
std::string_view ForceFeedbackSourceName(ForceFeedbackSource source) noexcept;
/// Throws common::ValidationError naming `what` (common::MustBeOneOf).
ForceFeedbackSource ParseForceFeedbackSource(std::string_view name, std::string_view what = "force_feedback");

/// f ≈ force_offset + gradient∘(p − anchor), per axis (see the file comment).
struct LocalForceModel {
  Eigen::Vector3d force_offset = Eigen::Vector3d::Zero();  ///< f_0, N
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();      ///< G = ∂f/∂p per axis, N/m
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();        ///< p_0, m (S)

  /// f_0 + G∘(p − p_0), N.
  Eigen::Vector3d Evaluate(const Eigen::Vector3d& p) const noexcept {
    return force_offset + gradient.cwiseProduct(p - anchor);
  }
};

struct LocalForceModelParams {
  double update_period_s = 1e-3;       ///< h, s, > 0: the time between two samples (the slave tick)
  double time_constant_s = 20e-3;      ///< τ of the forgetting λ = exp(−h/τ), s, > 0
  double min_position_spread_m = 1e-11;  ///< spread below which an axis falls back (file comment), m, > 0
  /// G_max per axis, N/m, >= 0; 0: the axis' model is its offset only (G = 0).
  Eigen::Vector3d max_gradient = Eigen::Vector3d(0.0, 0.0, 0.2);
  /// Throws common::ValidationError naming `LocalForceModelParams.<field>`.
  void ValidateOrThrow() const;
};

/// The fit's running sums (file comment), per axis.
struct LocalForceModelState {
  double weight = 0.0;                                    ///< W
  Eigen::Vector3d mean_p = Eigen::Vector3d::Zero();       ///< p̄, m
  Eigen::Vector3d mean_f = Eigen::Vector3d::Zero();       ///< f̄, N
  Eigen::Vector3d c_pp = Eigen::Vector3d::Zero();         ///< C_pp, m²
  Eigen::Vector3d c_pf = Eigen::Vector3d::Zero();         ///< C_pf, N·m
  LocalForceModel model{};                                ///< the model after the last update
};

class LocalForceModelEstimator {
 public:
  /// Validates `params` (common::ValidationError).
  explicit LocalForceModelEstimator(const LocalForceModelParams& params);

  /// The state after one sample (p, f): G = 0, f_0 = f, p_0 = p.
  LocalForceModelState MakeState(const Eigen::Vector3d& p, const Eigen::Vector3d& f) const noexcept;
  /// Adds the sample (p, f) and refits `state->model`. A non-finite sample is ignored. noexcept, no allocation.
  void Update(const Eigen::Vector3d& p, const Eigen::Vector3d& f, LocalForceModelState* state) const noexcept;

  const LocalForceModelParams& params() const noexcept { return params_; }
  double forgetting_factor() const noexcept { return lambda_; }

 private:
  LocalForceModelParams params_;
  double lambda_;
};

}  // namespace nanoteleop::teleop
