#include "simulation/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "common/error.h"
#include "common/validation.h"

namespace nanoteleop::simulation {
namespace {

struct ContextDeleter {
  void operator()(std::remove_pointer_t<SUNContext>* context) const noexcept {
    SUNContext c = context;
    SUNContext_Free(&c);
  }
};
struct VectorDeleter {
  void operator()(std::remove_pointer_t<N_Vector>* v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(std::remove_pointer_t<SUNMatrix>* m) const noexcept { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(std::remove_pointer_t<SUNLinearSolver>* s) const noexcept { SUNLinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* memory) const noexcept {
    void* m = memory;
    CVodeFree(&m);
  }
};

int MapStatus(OdeStatus status) noexcept {
  switch (status) {
    case OdeStatus::kOk:
      return 0;
    case OdeStatus::kRecoverable:
      return 1;
    case OdeStatus::kFatal:
      return -1;
  }
  return -1;
}

bool AllFinite(std::span<const double> values) noexcept {
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

void Check(int flag, const char* call) {
  if (flag < 0) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string text = std::string("CVODE setup failed: ") + call + " returned " + (name ? name : "?") + " (" +
                       std::to_string(flag) + ")";
    std::free(name);
    throw common::Error(text);
  }
}

}  // namespace

void CvodeOptions::ValidateOrThrow(int size, int num_roots) const {
  const common::Validator v("cvode");
  v.Positive("relative_tolerance", relative_tolerance, "");
  v.Require(static_cast<int>(absolute_tolerances.size()) == size, "absolute_tolerances.size",
            static_cast<double>(absolute_tolerances.size()), "", "= the number of states");
  for (const double a : absolute_tolerances) v.Positive("absolute_tolerances[i]", a, "");
  v.Require(state_scales.empty() || static_cast<int>(state_scales.size()) == size, "state_scales.size",
            static_cast<double>(state_scales.size()), "", "0 or the number of states");
  for (const double s : state_scales) v.Positive("state_scales[i]", s, "");
  v.Positive("time_scale", time_scale, "s");
  v.NonNegative("max_step", max_step, "s");
  v.NonNegative("initial_step", initial_step, "s");
  v.Positive("max_num_steps", static_cast<double>(max_num_steps), "");
  v.InClosedRange("max_order", max_order, "", 0, method == CvodeMethod::kBdf ? 5 : 12);
  v.Require(state_names.empty() || static_cast<int>(state_names.size()) == size, "state_names.size",
            static_cast<double>(state_names.size()), "", "0 or the number of states");
  v.Require(root_directions.empty() || static_cast<int>(root_directions.size()) == num_roots, "root_directions.size",
            static_cast<double>(root_directions.size()), "", "0 or the number of root functions");
  for (const int direction : root_directions) v.InClosedRange("root_directions[i]", direction, "", -1, 1);
}

struct CvodeIntegrator::Impl {
  OdeSystem system;
  CvodeOptions options;
  int n = 0;
  double ts = 1.0;
  std::vector<double> scale;
  std::vector<double> y_si;
  std::vector<double> f_si;
  std::vector<double> jac_si;
  std::vector<int> roots_found;
  std::array<char, 512> cvode_error{};  // last error text from CVODE's error handler
  bool nonfinite_rhs = false;
  bool stop_time_set = false;
  bool counters_stale = false;  // after CVodeReInit, until the next CVode call resets the linear-solver counters
  double current_time = 0.0;  // SI, time of the state held in `y`
  IntegratorSummary summary;
  IntegratorSummary base;  // counters of the runs before the last Reinitialize

  // Declaration order = reverse destruction order: the CVODE memory goes first, the context last.
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> context;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> abstol;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> work;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> matrix;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter> solver;
  std::unique_ptr<void, CvodeDeleter> cvode;

  static int Rhs(sunrealtype tau, N_Vector y, N_Vector ydot, void* data) noexcept {
    Impl& m = *static_cast<Impl*>(data);
    const double* yh = N_VGetArrayPointer(y);
    for (int i = 0; i < m.n; ++i) m.y_si[i] = yh[i] * m.scale[i];
    const OdeStatus status = m.system.rhs(m.system.context, tau * m.ts, m.y_si, m.f_si);
    double* fh = N_VGetArrayPointer(ydot);
    for (int i = 0; i < m.n; ++i) fh[i] = m.f_si[i] * m.ts / m.scale[i];
    if (status == OdeStatus::kOk && !AllFinite(m.f_si)) {
      // A NaN/inf reported as kOk is a plant bug: stop (a plant that expects trial states outside its domain
      // returns kRecoverable itself).
      m.nonfinite_rhs = true;
      return -1;
    }
    return MapStatus(status);
  }

  static int Jacobian(sunrealtype tau, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* data, N_Vector, N_Vector,
                      N_Vector) noexcept {
    Impl& m = *static_cast<Impl*>(data);
    const double* yh = N_VGetArrayPointer(y);
    for (int i = 0; i < m.n; ++i) m.y_si[i] = yh[i] * m.scale[i];
    std::fill(m.jac_si.begin(), m.jac_si.end(), 0.0);
    const OdeStatus status = m.system.jacobian(m.system.context, tau * m.ts, m.y_si, m.jac_si);
    for (int j = 0; j < m.n; ++j) {
      double* column = SUNDenseMatrix_Column(jac, j);
      for (int i = 0; i < m.n; ++i) column[i] = m.ts * m.jac_si[i * m.n + j] * m.scale[j] / m.scale[i];
    }
    if (status == OdeStatus::kOk && !AllFinite(m.jac_si)) return 1;
    return MapStatus(status);
  }

  static int Roots(sunrealtype tau, N_Vector y, sunrealtype* g, void* data) noexcept {
    Impl& m = *static_cast<Impl*>(data);
    const double* yh = N_VGetArrayPointer(y);
    for (int i = 0; i < m.n; ++i) m.y_si[i] = yh[i] * m.scale[i];
    return MapStatus(m.system.roots(m.system.context, tau * m.ts, m.y_si,
                                    std::span<double>(g, static_cast<std::size_t>(m.system.num_roots))));
  }

  static void ErrorHandler(int error_code, const char* module, const char* function, char* message,
                           void* data) noexcept {
    Impl& m = *static_cast<Impl*>(data);
    if (error_code == CV_WARNING) return;  // warnings (e.g. t + h = t) are not failures
    std::snprintf(m.cvode_error.data(), m.cvode_error.size(), "%s/%s: %s", module ? module : "",
                  function ? function : "", message ? message : "");
  }

  void RefreshCounters() noexcept {
    if (counters_stale) {
      const IntegratorSummary kept = summary;
      summary = base;
      summary.status = kept.status;
      summary.flag = kept.flag;
      summary.message_buffer = kept.message_buffer;
      summary.current_time = current_time;
      return;
    }
    void* mem = cvode.get();
    long value = 0;
    summary.num_steps = base.num_steps + (CVodeGetNumSteps(mem, &value) == CV_SUCCESS ? value : 0);
    summary.num_rhs_evals = base.num_rhs_evals + (CVodeGetNumRhsEvals(mem, &value) == CV_SUCCESS ? value : 0);
    long lin_rhs = 0;
    if (CVodeGetNumLinRhsEvals(mem, &lin_rhs) == CV_SUCCESS) summary.num_rhs_evals += lin_rhs;
    summary.num_jac_evals = base.num_jac_evals + (CVodeGetNumJacEvals(mem, &value) == CV_SUCCESS ? value : 0);
    summary.num_error_test_failures =
        base.num_error_test_failures + (CVodeGetNumErrTestFails(mem, &value) == CV_SUCCESS ? value : 0);
    summary.num_nonlinear_convergence_failures =
        base.num_nonlinear_convergence_failures +
        (CVodeGetNumNonlinSolvConvFails(mem, &value) == CV_SUCCESS ? value : 0);
    summary.num_root_evals = base.num_root_evals + (CVodeGetNumGEvals(mem, &value) == CV_SUCCESS ? value : 0);
    sunrealtype h = 0.0;
    if (CVodeGetLastStep(mem, &h) == CV_SUCCESS && h != 0.0) summary.last_step_size = h * ts;
    summary.current_time = current_time;
  }

  IntegratorStatus Fail(int flag, const char* call) noexcept {
    counters_stale = false;
    summary.status = IntegratorStatus::kFailure;
    summary.flag = flag;
    sunrealtype tcur = 0.0;
    const double t = CVodeGetCurrentTime(cvode.get(), &tcur) == CV_SUCCESS ? tcur * ts : current_time;
    char* name = CVodeGetReturnFlagName(flag);
    char* out = summary.message_buffer.data();
    const std::size_t size = summary.message_buffer.size();
    int used = std::snprintf(out, size, "CVODE failed at t = %.9g s: %s returned %s (%d)", t, call,
                             name ? name : "UNKNOWN", flag);
    std::free(name);
    auto append = [&](const char* format, auto... args) {
      if (used >= 0 && static_cast<std::size_t>(used) < size) {
        used += std::snprintf(out + used, size - static_cast<std::size_t>(used), format, args...);
      }
    };
    if (cvode_error[0] != '\0') append(": %s", cvode_error.data());
    if (nonfinite_rhs) append("; the right-hand side returned a non-finite derivative");
    append("; state [");
    const double* yh = N_VGetArrayPointer(y.get());
    for (int i = 0; i < n; ++i) {
      if (options.state_names.empty()) {
        append("%sy%d = %.9g", i ? ", " : "", i, yh[i] * scale[i]);
      } else {
        append("%s%s = %.9g", i ? ", " : "", options.state_names[static_cast<std::size_t>(i)].c_str(),
               yh[i] * scale[i]);
      }
    }
    append("] (SI)");
    RefreshCounters();
    return IntegratorStatus::kFailure;
  }

  IntegratorStatus ApplyTolerances(double rtol, std::span<const double> atol) noexcept {
    double* a = N_VGetArrayPointer(abstol.get());
    for (int i = 0; i < n; ++i) a[i] = atol[static_cast<std::size_t>(i)] / scale[static_cast<std::size_t>(i)];
    const int flag = CVodeSVtolerances(cvode.get(), rtol, abstol.get());
    return flag < 0 ? Fail(flag, "CVodeSVtolerances") : IntegratorStatus::kOk;
  }

  IntegratorStatus Finish(int flag, double tret, std::span<double> y_out, double* t_reached,
                          const char* call) noexcept {
    counters_stale = false;
    if (flag < 0) {
      return Fail(flag, call);
    }
    current_time = tret * ts;
    const double* yh = N_VGetArrayPointer(y.get());
    for (int i = 0; i < n; ++i) y_out[static_cast<std::size_t>(i)] = yh[i] * scale[static_cast<std::size_t>(i)];
    *t_reached = current_time;
    summary.flag = flag;
    summary.status = flag == CV_ROOT_RETURN ? IntegratorStatus::kRootFound : IntegratorStatus::kOk;
    RefreshCounters();
    return summary.status;
  }
};

CvodeIntegrator::CvodeIntegrator(const OdeSystem& system, const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const common::Validator v("ode_system");
  v.Positive("size", system.size, "");
  v.Require(system.rhs != nullptr, "rhs", 0.0, "", "set");
  v.NonNegative("num_roots", system.num_roots, "");
  v.Require(system.num_roots == 0 || system.roots != nullptr, "roots", 0.0, "", "set when num_roots > 0");
  options.ValidateOrThrow(system.size, system.num_roots);

  Impl& m = *impl_;
  m.system = system;
  m.options = options;
  m.n = system.size;
  m.ts = options.time_scale;
  const auto n = static_cast<std::size_t>(m.n);
  m.scale = options.state_scales.empty() ? std::vector<double>(n, 1.0) : options.state_scales;
  m.y_si.assign(n, 0.0);
  m.f_si.assign(n, 0.0);
  m.jac_si.assign(n * n, 0.0);
  m.roots_found.assign(static_cast<std::size_t>(std::max(system.num_roots, 1)), 0);

  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0 || context == nullptr) {
    throw common::Error("CVODE setup failed: SUNContext_Create");
  }
  m.context.reset(context);
  m.y.reset(N_VNew_Serial(m.n, context));
  m.abstol.reset(N_VNew_Serial(m.n, context));
  m.work.reset(N_VNew_Serial(m.n, context));
  if (!m.y || !m.abstol || !m.work) throw common::Error("CVODE setup failed: N_VNew_Serial");
  N_VConst(0.0, m.y.get());
  m.matrix.reset(SUNDenseMatrix(m.n, m.n, context));
  if (!m.matrix) throw common::Error("CVODE setup failed: SUNDenseMatrix");
  m.solver.reset(SUNLinSol_Dense(m.y.get(), m.matrix.get(), context));
  if (!m.solver) throw common::Error("CVODE setup failed: SUNLinSol_Dense");
  m.cvode.reset(CVodeCreate(options.method == CvodeMethod::kBdf ? CV_BDF : CV_ADAMS, context));
  if (!m.cvode) throw common::Error("CVODE setup failed: CVodeCreate");
  void* mem = m.cvode.get();
  Check(CVodeSetErrHandlerFn(mem, &Impl::ErrorHandler, &m), "CVodeSetErrHandlerFn");
  Check(CVodeInit(mem, &Impl::Rhs, 0.0, m.y.get()), "CVodeInit");
  Check(CVodeSetUserData(mem, &m), "CVodeSetUserData");
  if (m.ApplyTolerances(options.relative_tolerance, options.absolute_tolerances) != IntegratorStatus::kOk) {
    throw common::Error(std::string(m.summary.message()));
  }
  Check(CVodeSetLinearSolver(mem, m.solver.get(), m.matrix.get()), "CVodeSetLinearSolver");
  if (system.jacobian) Check(CVodeSetJacFn(mem, &Impl::Jacobian), "CVodeSetJacFn");
  Check(CVodeSetMaxNumSteps(mem, options.max_num_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) Check(CVodeSetMaxStep(mem, options.max_step / m.ts), "CVodeSetMaxStep");
  if (options.initial_step > 0.0) Check(CVodeSetInitStep(mem, options.initial_step / m.ts), "CVodeSetInitStep");
  if (options.max_order > 0) Check(CVodeSetMaxOrd(mem, options.max_order), "CVodeSetMaxOrd");
  if (options.stability_limit_detection && options.method == CvodeMethod::kBdf) {
    Check(CVodeSetStabLimDet(mem, SUNTRUE), "CVodeSetStabLimDet");
  }
  if (system.num_roots > 0) {
    Check(CVodeRootInit(mem, system.num_roots, &Impl::Roots), "CVodeRootInit");
    Check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
    if (!options.root_directions.empty()) {
      std::vector<int> directions = options.root_directions;
      Check(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");
    }
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

IntegratorStatus CvodeIntegrator::Reinitialize(double t0, std::span<const double> y0) noexcept {
  Impl& m = *impl_;
  m.RefreshCounters();
  m.base = m.summary;
  m.base.num_reinitializations = m.summary.num_reinitializations + 1;
  m.summary.num_reinitializations = m.base.num_reinitializations;
  double* yh = N_VGetArrayPointer(m.y.get());
  for (int i = 0; i < m.n; ++i) yh[i] = y0[static_cast<std::size_t>(i)] / m.scale[static_cast<std::size_t>(i)];
  m.cvode_error[0] = '\0';
  m.nonfinite_rhs = false;
  m.current_time = t0;
  const int flag = CVodeReInit(m.cvode.get(), t0 / m.ts, m.y.get());
  if (flag < 0) return m.Fail(flag, "CVodeReInit");
  m.summary.status = IntegratorStatus::kOk;
  m.summary.flag = flag;
  m.summary.message_buffer[0] = '\0';
  // CVodeReInit zeroes CVODE's counters (the linear solver's at the next CVode call): `base` holds the totals.
  m.counters_stale = true;
  return IntegratorStatus::kOk;
}

IntegratorStatus CvodeIntegrator::Advance(double t_out, bool stop_at_t_out, std::span<double> y,
                                          double* t_reached) noexcept {
  Impl& m = *impl_;
  const double eps = 8.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_out), m.ts);
  if (t_out - m.current_time <= eps) {
    // Nothing to integrate (CVODE refuses a tout this close to t0); report the current state.
    const double* yh = N_VGetArrayPointer(m.y.get());
    for (int i = 0; i < m.n; ++i) y[static_cast<std::size_t>(i)] = yh[i] * m.scale[static_cast<std::size_t>(i)];
    *t_reached = m.current_time;
    m.summary.status = IntegratorStatus::kOk;
    return IntegratorStatus::kOk;
  }
  if (stop_at_t_out || m.stop_time_set) {
    // CVODE 6.4 has no CVodeClearStopTime: a stop time far in the future lifts an earlier one.
    const double stop = stop_at_t_out ? t_out / m.ts : std::numeric_limits<double>::max();
    const int flag = CVodeSetStopTime(m.cvode.get(), stop);
    if (flag < 0) return m.Fail(flag, "CVodeSetStopTime");
    m.stop_time_set = stop_at_t_out;
  }
  sunrealtype tret = 0.0;
  const int flag = CVode(m.cvode.get(), t_out / m.ts, m.y.get(), &tret, CV_NORMAL);
  return m.Finish(flag, tret, y, t_reached, "CVode");
}

IntegratorStatus CvodeIntegrator::Step(double t_out, std::span<double> y, double* t_reached) noexcept {
  Impl& m = *impl_;
  sunrealtype tret = 0.0;
  if (m.stop_time_set) {
    const int stop_flag = CVodeSetStopTime(m.cvode.get(), std::numeric_limits<double>::max());
    if (stop_flag < 0) return m.Fail(stop_flag, "CVodeSetStopTime");
    m.stop_time_set = false;
  }
  const int flag = CVode(m.cvode.get(), t_out / m.ts, m.y.get(), &tret, CV_ONE_STEP);
  return m.Finish(flag, tret, y, t_reached, "CVode(CV_ONE_STEP)");
}

IntegratorStatus CvodeIntegrator::Interpolate(double t, int derivative_order, std::span<double> y) noexcept {
  Impl& m = *impl_;
  const int flag = CVodeGetDky(m.cvode.get(), t / m.ts, derivative_order, m.work.get());
  if (flag < 0) return m.Fail(flag, "CVodeGetDky");
  const double* w = N_VGetArrayPointer(m.work.get());
  const double time_factor = std::pow(m.ts, -derivative_order);
  for (int i = 0; i < m.n; ++i) {
    y[static_cast<std::size_t>(i)] = w[i] * m.scale[static_cast<std::size_t>(i)] * time_factor;
  }
  return IntegratorStatus::kOk;
}

void CvodeIntegrator::RootsFound(std::span<int> roots) const noexcept {
  Impl& m = *impl_;
  if (m.system.num_roots == 0) return;
  if (CVodeGetRootInfo(m.cvode.get(), m.roots_found.data()) != CV_SUCCESS) {
    std::fill(m.roots_found.begin(), m.roots_found.end(), 0);
  }
  const std::size_t count = std::min(roots.size(), static_cast<std::size_t>(m.system.num_roots));
  std::copy_n(m.roots_found.begin(), count, roots.begin());
}

IntegratorStatus CvodeIntegrator::SetTolerances(double relative_tolerance,
                                                std::span<const double> absolute_tolerances) noexcept {
  if (!(relative_tolerance > 0.0) || static_cast<int>(absolute_tolerances.size()) != impl_->n) {
    return impl_->Fail(CV_ILL_INPUT, "SetTolerances");
  }
  return impl_->ApplyTolerances(relative_tolerance, absolute_tolerances);
}

IntegratorStatus CvodeIntegrator::SetMaxStep(double max_step) noexcept {
  const int flag = CVodeSetMaxStep(impl_->cvode.get(), max_step > 0.0 ? max_step / impl_->ts : 0.0);
  return flag < 0 ? impl_->Fail(flag, "CVodeSetMaxStep") : IntegratorStatus::kOk;
}

const IntegratorSummary& CvodeIntegrator::summary() const noexcept {
  impl_->RefreshCounters();
  return impl_->summary;
}

int CvodeIntegrator::size() const noexcept { return impl_->n; }

double CvodeIntegrator::time() const noexcept { return impl_->current_time; }

}  // namespace nanoteleop::simulation
