#pragma once
/// Force-signal filters for the force channel of the bilateral controllers (H_f of docs/models.md §9.2/§9.3(a)),
/// discretised at the loop period T given in the parameters. Three axes at once (Eigen::Vector3d), one value per
/// axis; units are those of the input (N for forces). Parameters are validated at construction; the filter state
/// is a separate struct the caller owns (docs/conventions.md "Models constant, state outside"). `Update` is
/// noexcept, allocation-free and branch-light.
///
/// 1. First-order low-pass H(s) = 1/(s/ω_c + 1), ω_c = 2π·f_c, discretised step-invariant (zero-order hold):
///        y(n) = y(n−1) + a·(u(n) − y(n−1)),   a = 1 − exp(−ω_c·T).
///    Exact for piecewise-constant input; DC gain 1; stable for every f_c > 0.
/// 2. Second-order Butterworth low-pass H(s) = ω_c²/(s² + √2·ω_c·s + ω_c²), bilinear (Tustin) with the cutoff
///    prewarped (K = tan(π·f_c·T)), so |H(e^{jω_cT})| = 1/√2 exactly; requires f_c < 1/(2T). Direct form II
///    transposed:  y = b0·u + z1;  z1 = b1·u − a1·y + z2;  z2 = b2·u − a2·y, with
///        b0 = b2 = K²/N, b1 = 2K²/N, a1 = 2(K² − 1)/N, a2 = (1 − √2K + K²)/N,  N = 1 + √2K + K².
/// 3. Moving average over the last L samples (L ≤ kMaxWindow, storage fixed inside the state, no allocation):
///        y(n) = (1/L)·Σ_{k=0}^{L−1} u(n−k), averaging over the samples seen so far until the window has filled.
///    The running sum is recomputed from the buffer once per window to bound round-off drift.
/// Priming: with `prime_with_first_sample` the first Update sets the state to the steady state of its input, so a
/// filter started on a loaded cantilever does not feel a start-up transient.
/// `FrequencyResponse(ω)` evaluates the discrete transfer function at z = exp(jωT) (ω in rad/s), for the
/// two-port analysis (teleop/analysis.h).

#include <Eigen/Core>
#include <array>
#include <complex>

namespace nanoteleop::teleop {

struct LowPassParams {
  double cutoff_hz = 100.0;         ///< f_c, Hz, > 0 (and < 1/(2T) for the Butterworth)
  double sample_period_s = 1e-3;    ///< T, s, > 0
  bool prime_with_first_sample = true;
  /// Throws common::ValidationError (`first_order_low_pass.cutoff_hz (0 Hz) must be > 0`).
  void ValidateOrThrow(const char* struct_name) const;
};

class FirstOrderLowPass {
 public:
  struct State {
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    bool primed = false;
  };
  explicit FirstOrderLowPass(const LowPassParams& params);
  Eigen::Vector3d Update(const Eigen::Vector3d& u, State* state) const noexcept;
  std::complex<double> FrequencyResponse(double omega_rad_s) const noexcept;
  double coefficient() const noexcept { return a_; }
  const LowPassParams& params() const noexcept { return params_; }

 private:
  const LowPassParams params_;
  const double a_;
};

class ButterworthLowPass2 {
 public:
  struct State {
    Eigen::Vector3d z1 = Eigen::Vector3d::Zero();
    Eigen::Vector3d z2 = Eigen::Vector3d::Zero();
    bool primed = false;
  };
  explicit ButterworthLowPass2(const LowPassParams& params);
  Eigen::Vector3d Update(const Eigen::Vector3d& u, State* state) const noexcept;
  std::complex<double> FrequencyResponse(double omega_rad_s) const noexcept;
  const LowPassParams& params() const noexcept { return params_; }
  double b0() const noexcept { return b0_; }
  double b1() const noexcept { return b1_; }
  double a1() const noexcept { return a1_; }
  double a2() const noexcept { return a2_; }

 private:
  const LowPassParams params_;
  double b0_, b1_, b2_, a1_, a2_;
};

struct MovingAverageParams {
  static constexpr int kMaxWindow = 256;
  int window = 8;                  ///< L, samples, in [1, kMaxWindow]
  double sample_period_s = 1e-3;   ///< T, s (only for FrequencyResponse)
  void ValidateOrThrow() const;
};

class MovingAverage {
 public:
  struct State {
    std::array<Eigen::Vector3d, MovingAverageParams::kMaxWindow> buffer{};
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;  ///< samples in the buffer (≤ window)
    int next = 0;   ///< slot the next sample goes to
  };
  explicit MovingAverage(const MovingAverageParams& params);
  Eigen::Vector3d Update(const Eigen::Vector3d& u, State* state) const noexcept;
  std::complex<double> FrequencyResponse(double omega_rad_s) const noexcept;
  const MovingAverageParams& params() const noexcept { return params_; }

 private:
  const MovingAverageParams params_;
};

/// The force filter a controller embeds (H_f): none, first-order or second-order Butterworth.
enum class ForceFilterKind { kNone, kFirstOrder, kButterworth2 };

struct ForceFilterParams {
  ForceFilterKind kind = ForceFilterKind::kNone;
  LowPassParams low_pass{};  ///< used unless kind == kNone
  void ValidateOrThrow() const;
};

class ForceFilter {
 public:
  struct State {
    FirstOrderLowPass::State first_order;
    ButterworthLowPass2::State butterworth;
  };
  explicit ForceFilter(const ForceFilterParams& params);
  Eigen::Vector3d Update(const Eigen::Vector3d& u, State* state) const noexcept;
  std::complex<double> FrequencyResponse(double omega_rad_s) const noexcept;
  const ForceFilterParams& params() const noexcept { return params_; }

 private:
  const ForceFilterParams params_;
  // Both filters are built from valid dummy parameters when unused, so construction never depends on kind.
  const FirstOrderLowPass first_order_;
  const ButterworthLowPass2 butterworth_;
};

}  // namespace nanoteleop::teleop
