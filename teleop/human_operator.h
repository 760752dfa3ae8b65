#pragma once
/// The human operator holding the handle (Mihelj & Podobnik 2012, ch. 3, eqs. 3.11–3.18; docs/models.md §9.2):
///   F_h = G_CNS·u − Z_h·x̃,   G_CNS = G_a/(1 + G_f·G_a),   Z_h = G_p/(1 + G_f·G_a)          (3.16–3.18)
/// equivalently F_h = G_a·(u − G_f·F_h) − G_p·x̃: the muscle force is the activation response to the CNS command u
/// less the delayed neural force feedback, and the arm's passive impedance acts on the handle motion.
///   G_p = m_a·s² + b_a·s + k_a   (arm mass, tissue viscosity and stiffness, position form, 3.12)
///   G_a = 1/(τ_a·s + 1)          (muscle activation, first order, unit gain: u is in N of muscle force)
///   G_f = C·e^(−s·T_d)/(s + λ)   (neural force feedback, 3.14; C in 1/s, λ in 1/s, DC gain C/λ)
/// Realisation of the intention (structure documented here, an [R] choice, not the book's text):
///   - voluntary bandwidth: the CNS turns the intention x_intent (teleop/intention.h, minimum jerk) into a
///     reference x_r = H_v·x_intent, H_v = ω_v²/(s + ω_v)² (critically damped, ω_v = 2π·f_v, f_v = 5 Hz: "up to
///     5 Hz for generated or learned trajectories", ch. 3), with ẋ_r taken from the filter state (the intention's
///     own velocity is not used); DC gain 1, lag 2/ω_v ≈ 64 ms;
///   - x̃ acts as x_h − x_r in the spring and as the absolute motion in the mass and damper:
///     G_p·x̃ ≡ m_a·ẍ_h + b_a·ẋ_h + k_a·(x_h − x_r) (equilibrium-point control, Feldman's λ-model [L]: the CNS
///     shifts the arm's equilibrium to the reference; with the intention fixed this is exactly G_p·x_h);
///   - the CNS command is a PD on the position error, u = K_p·(x_r − x_h) + K_d·(ẋ_r − ẋ_h), through G_a.
///   Then, at fixed intention, −F_h/x_h = (G_p + G_a·(K_p + K_d·s))/(1 + G_f·G_a); with K_p = K_d = 0 it is Z_h.
///   With the §12 master the closed loop x_h/x_intent has unit DC gain and a −3 dB bandwidth of ≈ 9 Hz (H_v's
///   −6 dB at 5 Hz partly offset by the arm-plus-device mass resonating on k_a + K_p near 6 Hz; measured in
///   tests/teleop/human_operator_test.cc), inside the 1–10 Hz human motor bandwidth of ch. 3; 25 Hz is attenuated
///   to < 1 %.
/// Sign: along each axis of M, F_h > 0 pushes the handle toward +axis; x_h, ẋ_h, ẍ_h the handle motion (m, m/s,
/// m/s²). The three axes of M are independent copies with the same parameters.
/// Discretisation at the loop period T (fixed): H_v (two cascaded first-order sections), G_a and the rational
/// part of G_f by Tustin (bilinear, no
/// prewarping), the delay exactly as D = round(T_d/T) ≥ 1 samples in a fixed-capacity ring buffer (allocated in
/// `MakeState`, never per tick). So the discrete response at ω equals the continuous one with G_a, G_f evaluated at
/// the warped frequency ω_w = (2/T)·tan(ωT/2) (relative deviation ≈ (ωT)²/12: 8e-5 at 5 Hz, 1 kHz) and the delay
/// exactly D·T; the passive terms use the supplied ẋ_h, ẍ_h directly. Because the delay is ≥ 1 sample there is
/// no algebraic loop. Stability: |G_f·G_a| ≤ C/λ < 1 at all ω, so the neural loop is stable for any delay
/// (small-gain theorem); `ValidateOrThrow` requires C/λ < 1.
/// The arm mass: F_h includes −m_a·ẍ_h for the supplied acceleration. In a coupled simulation with the device,
/// lump m_a into the device mass (integrate with m_m + m_a) and apply `force_without_inertia`; the neural
/// feedback uses the full F_h with the previous tick's acceleration (a one-tick lag behind a ≥ 30 ms delay).
/// Defaults: m_a 0.1 kg, b_a 2 N·s/m, k_a 300 N/m (docs/models.md §12; §9.2 ranges [L, approximate]); τ_a = 35 ms
/// (muscle activation 30–40 ms [L, approximate]); C = 5 1/s, λ = 10 1/s (1.6 Hz CNS bandwidth, DC feedback gain
/// 0.5), T_d = 40 ms (long-latency reflex ~30–50 ms [L, approximate]); K_p = 200 N/m, K_d = 10 N·s/m [R, chosen
/// so the tracking bandwidth with the §12 master stays below 10 Hz]; f_v = 5 Hz (ch. 3).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "teleop/intention.h"

namespace nanoteleop::teleop {

enum class OperatorStatus : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,  ///< NaN/inf in the intention or handle state; the state is untouched.
};

struct HumanOperatorParams {
  double arm_mass = 0.1;                   ///< m_a, kg (≥ 0).
  double arm_damping = 2.0;                ///< b_a, N·s/m (≥ 0).
  double arm_stiffness = 300.0;            ///< k_a, N/m (≥ 0).
  double activation_time_constant = 0.035; ///< τ_a, s (> 0).
  double feedback_gain = 5.0;              ///< C, 1/s (≥ 0).
  double feedback_pole = 10.0;             ///< λ, 1/s (> 0).
  double feedback_delay = 0.04;            ///< T_d, s (≥ 0; rounded to D·T with D ≥ 1).
  double position_gain = 200.0;            ///< K_p, N/m (≥ 0).
  double velocity_gain = 10.0;             ///< K_d, N·s/m (≥ 0).
  double voluntary_bandwidth = 5.0;        ///< f_v, Hz (> 0): corner of H_v.

  /// Messages read "human_operator.feedback_gain (20 1/s) must be < feedback_pole (10 1/s) …".
  void ValidateOrThrow() const;
};

/// Fixed-capacity delay line: `Push(x)` then `Delayed()` returns the value pushed `delay` pushes ago (the initial
/// fill value until then). Storage is allocated once at construction.
template <typename T>
class FixedDelayLine {
 public:
  FixedDelayLine(int delay, const T& fill) : buffer_(static_cast<std::size_t>(delay), fill) {}
  /// The value pushed `delay()` pushes ago.
  const T& Delayed() const noexcept { return buffer_[head_]; }
  /// Overwrites the oldest value (returned by Delayed() before the push) with `value`.
  void Push(const T& value) noexcept {
    buffer_[head_] = value;
    head_ = head_ + 1 == buffer_.size() ? 0 : head_ + 1;
  }
  int delay() const noexcept { return static_cast<int>(buffer_.size()); }

 private:
  std::vector<T> buffer_;
  std::size_t head_ = 0;
};

/// Caller-owned state (per-axis Vector3d), made by `HumanOperator::MakeState`.
struct HumanOperatorState {
  Eigen::Vector3d reference_stage1 = Eigen::Vector3d::Zero();  ///< first section of H_v, m.
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();         ///< x_r, m.
  Eigen::Vector3d previous_intention = Eigen::Vector3d::Zero();  ///< x_intent at the previous tick, m.
  Eigen::Vector3d activation = Eigen::Vector3d::Zero();        ///< G_a output (muscle force), N.
  Eigen::Vector3d activation_input = Eigen::Vector3d::Zero();  ///< previous u − y, N.
  Eigen::Vector3d feedback = Eigen::Vector3d::Zero();          ///< y = G_f output, N.
  Eigen::Vector3d feedback_input = Eigen::Vector3d::Zero();    ///< previous delayed F_h, N.
  FixedDelayLine<Eigen::Vector3d> delayed_force{1, Eigen::Vector3d::Zero()};  ///< F_h history, N.
};

/// The handle motion as the operator's hand experiences it (in M).
struct HandState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< x_h, m.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< ẋ_h, m/s.
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< ẍ_h, m/s² (may be the previous tick's).
};

struct HumanOperatorOutput {
  Eigen::Vector3d f_h_M = Eigen::Vector3d::Zero();                  ///< F_h on the handle, N, in M.
  Eigen::Vector3d force_without_inertia = Eigen::Vector3d::Zero();  ///< F_h + m_a·ẍ_h, N.
  Eigen::Vector3d muscle_command = Eigen::Vector3d::Zero();         ///< u, N.
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();              ///< x_r, m.
  OperatorStatus status = OperatorStatus::kOk;
};

class HumanOperator {
 public:
  /// Validates (throws common::ValidationError) and precomputes the Tustin coefficients.
  HumanOperator(const HumanOperatorParams& params, double time_step);

  /// Relaxed state (zero activation, empty feedback history) with the reference at rest at `initial_intention`
  /// (m, in M); allocates the delay line (D entries).
  HumanOperatorState MakeState(const Eigen::Vector3d& initial_intention = Eigen::Vector3d::Zero()) const;

  /// One tick: the force of the hand on the handle. noexcept, no allocation.
  HumanOperatorOutput Step(const IntentionSample& intention, const HandState& hand,
                           HumanOperatorState* state) const noexcept;

  int delay_samples() const { return delay_samples_; }
  double effective_delay() const { return delay_samples_ * time_step_; }
  double time_step() const { return time_step_; }
  const HumanOperatorParams& params() const { return params_; }

 private:
  HumanOperatorParams params_;
  double time_step_;
  int delay_samples_;
  // Tustin: a_k = pa·a_{k−1} + qa·(e_k + e_{k−1});  y_k = pf·y_{k−1} + qf·(w_k + w_{k−1}).
  double pa_, qa_, pf_, qf_;
  // Tustin sections of H_v: r_k = pv·r_{k−1} + qv·(in_k + in_{k−1}); ω_v for ẋ_r = ω_v·(r1 − r2).
  double pv_, qv_, omega_v_;
};

}  // namespace nanoteleop::teleop
