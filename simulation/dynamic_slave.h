#pragma once
/// The dynamic slave: the ODE plant of simulation/slave_plant.h integrated by CVODE, one tick at a time.
///
/// Per tick (Advance): the command ramp of the tick is set, CVODE integrates to the end of the tick with a stop
/// time there (so the next tick's command is never sampled early) and stops at every root; a root that changes a
/// mode (contact made/lost, neck formed/ruptured) restarts CVODE with CVodeReInit, because the mode-locked
/// right-hand side changes there. Failures are returned as kSolverFailure with the integrator's message (time,
/// state vector, CVODE flag name), never hidden.
/// Options (DynamicSlaveOptions, slave_model.h): BDF by default — the contact stiffness (Hertz, ~100 N/m against
/// k_c ~ 0.1 N/m) makes the problem stiff in contact, and BDF's damping of unresolved ringing lets it take steps
/// longer than the cantilever period during slow quasi-static motion; Adams is available for free flight.
/// Absolute tolerances: `position_tolerance` (m, default 1e-15) for Z, z_t and x_t, × the mode's ω for the
/// velocities: indentations are ~0.1 nm and the summaries (docs/force-curve.md) are wanted to 1e-4 of them.
/// Reset uses the quasi-static equilibrium at the initial piezo position, at rest.
/// SlaveOutput::extrema: the minima of gap and deflection over the tick, taken at the tick's start and end and at
/// every root stop; the plant's roots g3 (ḋ = 0 in contact) and g4 (δ̇ = 0) stop at the interior minima, so the
/// extrema do not depend on the tick length (to the integration tolerance).

#include <array>
#include <memory>
#include <span>
#include <string_view>

#include "simulation/cvode_integrator.h"
#include "simulation/quasi_static_slave.h"
#include "simulation/slave_model.h"
#include "simulation/slave_plant.h"

namespace nanoteleop::simulation {

class DynamicSlave final : public SlaveModel {
 public:
  /// Validates and builds the plant and the integrator (allocates; throws common::ValidationError).
  explicit DynamicSlave(const SlaveParams& params, const DynamicSlaveOptions& options = {});

  SlaveStatus Reset(double piezo_position, bool neck_formed, SlaveOutput* output) noexcept override;
  SlaveStatus Advance(double piezo_command, double dt, SlaveOutput* output) noexcept override;
  std::string_view failure_message() const noexcept override { return std::string_view(message_.data()); }
  SlaveModelKind kind() const noexcept override { return SlaveModelKind::kDynamic; }
  double cantilever_stiffness() const noexcept override { return plant_->cantilever().stiffness(); }
  const contact::TipSampleContact& tip_sample() const noexcept override { return plant_->tip_sample(); }

  const SlavePlant& plant() const noexcept { return *plant_; }
  /// Step counts etc., accumulated since construction.
  const IntegratorSummary& integrator_summary() const noexcept { return integrator_.summary(); }
  /// Mode changes (restarts) since construction.
  long num_mode_changes() const noexcept { return num_mode_changes_; }

 private:
  void IncludeInExtrema(double t, std::span<const double> y, SlaveTickExtrema* extrema) const noexcept;

  std::unique_ptr<SlavePlant> plant_;  // heap: its address is the OdeSystem context
  CvodeIntegrator integrator_;
  QuasiStaticSlave equilibrium_;
  DynamicSlaveOptions options_;
  std::array<double, SlavePlant::kMaxSize> y_{};
  double time_ = 0.0;
  double command_ = 0.0;
  bool reset_ = false;
  long num_mode_changes_ = 0;
  std::array<char, 2048> message_{};
};

}  // namespace nanoteleop::simulation
