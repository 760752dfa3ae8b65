#pragma once
/// RAII adapter around SUNDIALS CVODE 6.4 (the only file of nanoteleop that includes SUNDIALS headers; this header
/// does not, so users of simulation/ never see SUNDIALS).
///
/// The system is dy/dt = f(t, y) in SI, optionally with an analytic Jacobian ∂f/∂y and root functions g(t, y)
/// whose zero crossings stop the integration (events). Inside, the adapter integrates the scaled problem
///   τ = t/t_s,  ŷ_i = y_i/s_i,  dŷ_i/dτ = (t_s/s_i)·f_i,  Ĵ_ij = t_s·J_ij·s_j/s_i
/// with user scales (e.g. 1 µs, 1 nm, 1 nm/µs from common::CharacteristicScales), so that the Newton matrix and the
/// error weights are O(1) quantities; every value crossing the interface (times, states, tolerances, step sizes)
/// is SI.
///
/// Callbacks are plain function pointers with a context pointer (no virtual call per right-hand side); they must
/// not throw (noexcept) and return OdeStatus: kOk → 0, kRecoverable → +1 (CVODE retries with a smaller step),
/// kFatal → −1 (the integration stops); a non-finite derivative returned with kOk counts as kFatal. A failure is never hidden: `Advance` returns kFailure and `summary()`
/// holds a message naming the simulated time, the state vector and CVODE's flag name, e.g.
///   "CVODE failed at t = 1.234e-05 s: CV_RHSFUNC_FAIL (-8): <CVODE's text>; state [z = 1e-09, v = nan]".
/// Construction may allocate and throw; Advance, Step, Reinitialize and the accessors do not (a failure message
/// is formatted into a fixed buffer; CVodeGetReturnFlagName mallocs a few bytes on that path only).

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace nanoteleop::simulation {

/// Status of a plant callback (right-hand side, Jacobian).
enum class OdeStatus {
  kOk,           ///< success
  kRecoverable,  ///< e.g. a trial state outside the model's domain: CVODE retries with a smaller step
  kFatal,        ///< unrecoverable: the integration stops with a failure
};

/// The ODE system as function pointers. `context` is passed back unchanged. Spans are SI.
struct OdeSystem {
  void* context = nullptr;
  int size = 0;  ///< number of states (> 0)
  /// ydot = f(t, y).
  OdeStatus (*rhs)(void* context, double t, std::span<const double> y, std::span<double> ydot) noexcept = nullptr;
  /// Optional analytic Jacobian, row-major: jacobian[i·size + j] = ∂f_i/∂y_j. Null = CVODE difference quotients.
  OdeStatus (*jacobian)(void* context, double t, std::span<const double> y, std::span<double> jacobian) noexcept =
      nullptr;
  int num_roots = 0;  ///< number of root functions (≥ 0)
  /// g(t, y); required when num_roots > 0.
  OdeStatus (*roots)(void* context, double t, std::span<const double> y, std::span<double> g) noexcept = nullptr;
};

enum class CvodeMethod { kBdf, kAdams };

/// Options, SI. Vectors have `size` entries (or are empty for the defaults noted).
struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kBdf;
  double relative_tolerance = 1e-8;
  std::vector<double> absolute_tolerances;  ///< per state, SI (required, > 0)
  std::vector<double> state_scales;         ///< s_i, SI (> 0); empty = 1 for every state
  double time_scale = 1e-6;                 ///< t_s, s (> 0)
  double max_step = 0.0;                    ///< s; 0 = unlimited
  double initial_step = 0.0;                ///< s; 0 = CVODE's estimate
  long max_num_steps = 1000000;             ///< per Advance call (CVodeSetMaxNumSteps)
  int max_order = 0;                        ///< 0 = CVODE's default (5 for BDF, 12 for Adams)
  bool stability_limit_detection = false;   ///< BDF only (CVodeSetStabLimDet)
  std::vector<std::string> state_names;     ///< for messages; empty = y0, y1, …
  /// Per root function: +1 reports only crossings with g increasing, −1 only decreasing, 0 both
  /// (CVodeSetRootDirection); empty = 0 for every root.
  std::vector<int> root_directions;

  /// Throws common::ValidationError ("cvode.relative_tolerance (0) must be > 0") for a system of `size` states
  /// and `num_roots` root functions.
  void ValidateOrThrow(int size, int num_roots = 0) const;
};

enum class IntegratorStatus {
  kOk,          ///< reached the requested time
  kRootFound,   ///< stopped at an event; `RootsFound` tells which root and its direction
  kFailure,     ///< CVODE failed; see summary().message()
};

/// Counters accumulate over Reinitialize calls; `status`/`flag` describe the last Advance.
struct IntegratorSummary {
  IntegratorStatus status = IntegratorStatus::kOk;
  int flag = 0;                 ///< last CVODE return flag
  long num_steps = 0;
  long num_rhs_evals = 0;       ///< CVODE's f evaluations (including those for difference-quotient Jacobians)
  long num_jac_evals = 0;
  long num_error_test_failures = 0;
  long num_nonlinear_convergence_failures = 0;
  long num_root_evals = 0;
  long num_reinitializations = 0;
  double last_step_size = 0.0;  ///< s
  double current_time = 0.0;    ///< s
  std::array<char, 1536> message_buffer{};  ///< NUL-terminated; empty unless status == kFailure

  std::string_view message() const { return std::string_view(message_buffer.data()); }
};

/// Owns SUNContext, N_Vectors, SUNMatrix, SUNLinearSolver and the CVODE memory. Move-only.
class CvodeIntegrator {
 public:
  /// Creates the solver for `system` with `options` (validated; throws common::ValidationError, or
  /// common::Error naming the CVODE call if SUNDIALS setup fails). The initial state is set by Initialize.
  CvodeIntegrator(const OdeSystem& system, const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// (Re)starts at (t0, y0) with fresh history (CVodeReInit); also the way to restart after an event that
  /// changed the right-hand side discontinuously. Returns kFailure with a message on error.
  IntegratorStatus Reinitialize(double t0, std::span<const double> y0) noexcept;

  /// Integrates towards `t_out` (CV_NORMAL; with `stop_at_t_out` the solver never steps past t_out, so a
  /// right-hand side that changes after t_out is never sampled). Writes the state at the returned time to `y`
  /// and the time to `*t_reached`. Returns kOk, kRootFound (then *t_reached is the root time) or kFailure.
  IntegratorStatus Advance(double t_out, bool stop_at_t_out, std::span<double> y, double* t_reached) noexcept;

  /// One internal step (CV_ONE_STEP) towards `t_out`; same returns as Advance.
  IntegratorStatus Step(double t_out, std::span<double> y, double* t_reached) noexcept;

  /// Dense output y(t) (k = 0) or its derivative (k = 1) for t within the last step (CVodeGetDky), SI.
  IntegratorStatus Interpolate(double t, int derivative_order, std::span<double> y) noexcept;

  /// After kRootFound: for each root function, 0 (no crossing), +1 (g increasing) or −1 (g decreasing).
  void RootsFound(std::span<int> roots) const noexcept;

  /// Tolerances (SI) may change between Advance calls, e.g. per regime; takes effect on the next step.
  IntegratorStatus SetTolerances(double relative_tolerance, std::span<const double> absolute_tolerances) noexcept;
  /// s; 0 = unlimited.
  IntegratorStatus SetMaxStep(double max_step) noexcept;

  /// Counters are refreshed on every call.
  const IntegratorSummary& summary() const noexcept;
  int size() const noexcept;
  /// The current internal time (SI) of the solver.
  double time() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nanoteleop::simulation
