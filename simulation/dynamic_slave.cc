#include "simulation/dynamic_slave.h"

#include <cmath>
#include <cstdio>

namespace nanoteleop::simulation {
namespace {

std::unique_ptr<SlavePlant> MakePlant(const SlaveParams& params) { return std::make_unique<SlavePlant>(params); }

}  // namespace

DynamicSlave::DynamicSlave(const SlaveParams& params, const DynamicSlaveOptions& options)
    : plant_(MakePlant(params)),
      integrator_(plant_->MakeOdeSystem(), plant_->MakeCvodeOptions(options)),
      equilibrium_(params.tip_sample, params.cantilever.stiffness),
      options_(options) {
  plant_->SetRestVelocity(options.position_tolerance * plant_->cantilever().angular_frequency());
}

void DynamicSlave::IncludeInExtrema(double t, std::span<const double> y, SlaveTickExtrema* extrema) const noexcept {
  const double piezo = plant_->params().piezo.ideal ? plant_->CommandAt(t) : y[SlavePlant::kPiezoPosition];
  const double gap = y[SlavePlant::kTipPosition];
  extrema->Include(t, piezo, gap, gap - piezo);
}

SlaveStatus DynamicSlave::Reset(double piezo_position, bool neck_formed, SlaveOutput* output) noexcept {
  message_[0] = '\0';
  output->ClearEvents();
  reset_ = false;
  QuasiStaticState state;
  const QuasiStaticStatus status = equilibrium_.Initialize(piezo_position, neck_formed, &state);
  if (status != QuasiStaticStatus::kOk) {
    std::snprintf(message_.data(), message_.size(),
                  "dynamic slave: no stable equilibrium at piezo position %.9g m (reset)", piezo_position);
    return status == QuasiStaticStatus::kInvalidInput ? SlaveStatus::kInvalidInput : SlaveStatus::kNoEquilibrium;
  }
  y_.fill(0.0);
  y_[SlavePlant::kPiezoPosition] = piezo_position;
  y_[SlavePlant::kTipPosition] = state.gap;
  plant_->SetModes(SlavePlant::Modes{state.in_contact, state.neck});
  plant_->SetCommandRamp(0.0, piezo_position, 0.0, piezo_position);
  time_ = 0.0;
  command_ = piezo_position;
  const std::span<const double> y(y_.data(), static_cast<std::size_t>(plant_->size()));
  if (integrator_.Reinitialize(0.0, y) != IntegratorStatus::kOk) {
    std::snprintf(message_.data(), message_.size(), "dynamic slave: %.*s",
                  static_cast<int>(integrator_.summary().message().size()), integrator_.summary().message().data());
    return SlaveStatus::kSolverFailure;
  }
  reset_ = true;
  output->state = plant_->MakeState(0.0, y);
  return SlaveStatus::kOk;
}

SlaveStatus DynamicSlave::Advance(double piezo_command, double dt, SlaveOutput* output) noexcept {
  message_[0] = '\0';
  output->ClearEvents();
  if (!(dt > 0.0) || !std::isfinite(piezo_command) || !reset_) {
    std::snprintf(message_.data(), message_.size(), "dynamic slave: invalid input (piezo command %.9g m, dt %.9g s%s)",
                  piezo_command, dt, reset_ ? "" : ", not reset");
    return SlaveStatus::kInvalidInput;
  }
  const double t_end = time_ + dt;
  plant_->SetCommandRamp(time_, command_, t_end, piezo_command);
  const std::span<double> y(y_.data(), static_cast<std::size_t>(plant_->size()));
  IncludeInExtrema(time_, y, &output->extrema);
  int events_in_tick = 0;
  double t = time_;
  for (;;) {
    const IntegratorStatus status = integrator_.Advance(t_end, true, y, &t);
    if (status == IntegratorStatus::kFailure) {
      const std::string_view m = integrator_.summary().message();
      std::snprintf(message_.data(), message_.size(), "dynamic slave: %.*s", static_cast<int>(m.size()), m.data());
      reset_ = false;
      return SlaveStatus::kSolverFailure;
    }
    if (status == IntegratorStatus::kOk) break;
    // A root: switch modes, restart if one changed.
    std::array<int, SlavePlant::kNumRoots> roots{};
    integrator_.RootsFound(roots);
    std::array<SlaveEvent, SlavePlant::kNumRoots> events{};
    int num_events = 0;
    const int changed = plant_->ApplyRoots(roots, t, y, &events, &num_events);
    for (int i = 0; i < num_events; ++i) output->AddEvent(events[static_cast<std::size_t>(i)]);
    // Every root stop is a state of the trajectory; the g3/g4 roots are the interior minima themselves.
    IncludeInExtrema(t, y, &output->extrema);
    if (changed > 0) {
      ++num_mode_changes_;
      if (integrator_.Reinitialize(t, y) != IntegratorStatus::kOk) {
        const std::string_view m = integrator_.summary().message();
        std::snprintf(message_.data(), message_.size(), "dynamic slave: %.*s", static_cast<int>(m.size()), m.data());
        reset_ = false;
        return SlaveStatus::kSolverFailure;
      }
    }
    if (++events_in_tick > options_.max_events_per_tick) {
      std::snprintf(message_.data(), message_.size(),
                    "dynamic slave: more than %d events in one tick at t = %.9g s (gap %.9g m, tip velocity %.9g "
                    "m/s): chattering at a switching surface",
                    options_.max_events_per_tick, t, y[SlavePlant::kTipPosition], y[SlavePlant::kTipVelocity]);
      reset_ = false;
      return SlaveStatus::kSolverFailure;
    }
  }
  time_ = t_end;
  command_ = piezo_command;
  output->state = plant_->MakeState(t_end, y);
  IncludeInExtrema(t_end, y, &output->extrema);
  return SlaveStatus::kOk;
}

}  // namespace nanoteleop::simulation
