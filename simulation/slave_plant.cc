#include "simulation/slave_plant.h"

#include <cmath>
#include <limits>

#include "common/physical_constants.h"
#include "common/characteristic_scales.h"

namespace nanoteleop::simulation {
namespace {

const SlaveParams& Validated(const SlaveParams& params) {
  params.ValidateOrThrow();
  return params;
}

OdeStatus Rhs(void* context, double t, std::span<const double> y, std::span<double> ydot) noexcept {
  return static_cast<const SlavePlant*>(context)->CalcTimeDerivatives(t, y, ydot);
}
OdeStatus Jac(void* context, double t, std::span<const double> y, std::span<double> jacobian) noexcept {
  return static_cast<const SlavePlant*>(context)->CalcJacobian(t, y, jacobian);
}
OdeStatus Roots(void* context, double t, std::span<const double> y, std::span<double> g) noexcept {
  return static_cast<const SlavePlant*>(context)->CalcRoots(t, y, g);
}

}  // namespace

SlavePlant::SlavePlant(const SlaveParams& params)
    : params_(Validated(params)), contact_(params.tip_sample), cantilever_(params.cantilever) {
  size_ = params_.lateral_mode ? 6 : 4;
  contact_gap_ = contact_.contact_gap();
  formation_gap_ = contact_.formation_gap();
  release_gap_ = contact_.release_gap();
  release_gap_below_ = std::nextafter(release_gap_, 0.0);
  const nanophysics::CapillaryModel* capillary = contact_.interaction().capillary();
  has_neck_model_ = capillary != nullptr && capillary->can_form_neck();
  if (has_neck_model_) {
    neck_formation_gap_ = capillary->formation_gap();
    rupture_distance_ = capillary->rupture_distance();
  }
  const auto& interaction = contact_.interaction().params();
  if (interaction.viscous_enabled) {
    viscosity_root_r_ = interaction.viscous.sample_viscosity * std::sqrt(interaction.van_der_waals.tip_radius);
  }
  rest_velocity_ = DynamicSlaveOptions{}.position_tolerance * cantilever_.angular_frequency();
  piezo_omega_ = 2.0 * common::kPi * params_.piezo.natural_frequency;
  piezo_zeta_ = params_.piezo.damping_ratio;
}

void SlavePlant::SetCommandRamp(double t0, double z0, double t1, double z1) noexcept {
  ramp_t0_ = t0;
  ramp_z0_ = z0;
  ramp_t1_ = t1 > t0 ? t1 : t0;
  ramp_z1_ = z1;
}

double SlavePlant::CommandAt(double t) const noexcept {
  if (ramp_t1_ == ramp_t0_) return ramp_z1_;
  return ramp_z0_ + (ramp_z1_ - ramp_z0_) * (t - ramp_t0_) / (ramp_t1_ - ramp_t0_);
}

double SlavePlant::CommandRateAt(double /*t*/) const noexcept {
  if (ramp_t1_ == ramp_t0_) return 0.0;
  return (ramp_z1_ - ramp_z0_) / (ramp_t1_ - ramp_t0_);
}

common::ForceGradient<double> SlavePlant::CalcPhysicalForce(bool neck_formed, bool in_contact, double gap,
                                                            double gap_rate) const noexcept {
  return contact_.CalcForces<double>(neck_formed, in_contact, gap, gap_rate).Total();
}

SlavePlant::TipForce SlavePlant::CalcTipForce(double gap, double gap_rate) const noexcept {
  const bool neck = modes_.neck.formed;
  TipForce out;
  if (!modes_.in_contact) {
    if (gap >= formation_gap_) {
      const common::ForceGradient<double> f = CalcPhysicalForce(neck, false, gap, gap_rate);
      out.force = f.force;
      out.gradient = f.gradient;
    } else {  // first-order extension of the out-of-contact branch below d_f
      const common::ForceGradient<double> f = CalcPhysicalForce(neck, false, formation_gap_, gap_rate);
      out.force = f.force + f.gradient * (gap - formation_gap_);
      out.gradient = f.gradient;
    }
    return out;
  }
  if (gap < release_gap_) {
    const common::ForceGradient<double> f = CalcPhysicalForce(neck, true, gap, gap_rate);
    out.force = f.force;
    out.gradient = f.gradient;
    if (viscosity_root_r_ > 0.0 && gap < contact_gap_) {
      out.rate_gradient = -viscosity_root_r_ * std::sqrt(contact_gap_ - gap);
    }
  } else {  // the contact branch held at its value at d_r⁻ above d_r
    out.force = CalcPhysicalForce(neck, true, release_gap_below_, 0.0).force;
  }
  return out;
}

OdeStatus SlavePlant::CalcTimeDerivatives(double t, std::span<const double> y, std::span<double> ydot) const noexcept {
  const double gap = y[kTipPosition];
  // Refuse trial states far on the wrong side of the switching surface: CVODE then shortens the step.
  const double margin = 0.1 * contact_gap_;
  if ((!modes_.in_contact && gap < formation_gap_ - margin) || (modes_.in_contact && gap > release_gap_ + margin)) {
    return OdeStatus::kRecoverable;
  }
  const bool ideal = params_.piezo.ideal;
  const double z = ideal ? CommandAt(t) : y[kPiezoPosition];
  const double zdot = ideal ? CommandRateAt(t) : y[kPiezoVelocity];
  const TipForce f = CalcTipForce(gap, y[kTipVelocity]);
  actuators::CantileverState state;
  state.position = gap;
  state.velocity = y[kTipVelocity];
  if (size_ == 6) {
    state.lateral_position = y[kLateralPosition];
    state.lateral_velocity = y[kLateralVelocity];
  }
  actuators::CantileverInputs inputs;
  inputs.base_position = z;
  inputs.base_velocity = zdot;
  inputs.tip_force = f.force;
  actuators::CantileverDerivatives d;
  const actuators::CantileverDynamicsStatus status = cantilever_.CalcTimeDerivatives(state, inputs, &d);
  if (ideal) {
    ydot[kPiezoPosition] = zdot;
    ydot[kPiezoVelocity] = 0.0;
  } else {
    ydot[kPiezoPosition] = zdot;
    ydot[kPiezoVelocity] =
        piezo_omega_ * piezo_omega_ * (CommandAt(t) - z) - 2.0 * piezo_zeta_ * piezo_omega_ * zdot;
  }
  ydot[kTipPosition] = d.position;
  ydot[kTipVelocity] = d.velocity;
  if (size_ == 6) {
    ydot[kLateralPosition] = d.lateral_position;
    ydot[kLateralVelocity] = d.lateral_velocity;
  }
  return status == actuators::CantileverDynamicsStatus::kOk ? OdeStatus::kOk : OdeStatus::kRecoverable;
}

OdeStatus SlavePlant::CalcJacobian(double /*t*/, std::span<const double> y, std::span<double> jacobian) const noexcept {
  const int n = size_;
  auto J = [&](int i, int j) -> double& { return jacobian[static_cast<std::size_t>(i * n + j)]; };
  const double m = cantilever_.effective_mass();
  const double k = cantilever_.stiffness();
  const double c = cantilever_.damping();
  const TipForce f = CalcTipForce(y[kTipPosition], y[kTipVelocity]);
  if (!params_.piezo.ideal) {
    J(kPiezoPosition, kPiezoVelocity) = 1.0;
    J(kPiezoVelocity, kPiezoPosition) = -piezo_omega_ * piezo_omega_;
    J(kPiezoVelocity, kPiezoVelocity) = -2.0 * piezo_zeta_ * piezo_omega_;
    J(kTipVelocity, kPiezoPosition) = k / m;
    J(kTipVelocity, kPiezoVelocity) = c * cantilever_.base_damping_fraction() / m;
  }
  J(kTipPosition, kTipVelocity) = 1.0;
  J(kTipVelocity, kTipPosition) = (f.gradient - k) / m;
  J(kTipVelocity, kTipVelocity) = (f.rate_gradient - c) / m;
  if (n == 6) {
    J(kLateralPosition, kLateralVelocity) = 1.0;
    J(kLateralVelocity, kLateralPosition) = -cantilever_.lateral_stiffness() / cantilever_.lateral_effective_mass();
    J(kLateralVelocity, kLateralVelocity) = -cantilever_.lateral_damping() / cantilever_.lateral_effective_mass();
  }
  return OdeStatus::kOk;
}

OdeStatus SlavePlant::CalcRoots(double t, std::span<const double> y, std::span<double> g) const noexcept {
  // Each surface is shifted by ±ε towards the far side of the current mode, so that right after a switch the new
  // mode's root function is 2ε away from zero (CVODE refuses a root that is exactly zero at and just after a
  // restart, which happens when the tip creeps through a0 at pm/s speeds).
  const double gap = y[kTipPosition];
  const double eps = kSwitchingHysteresis;
  if (has_neck_model_) {
    g[0] = modes_.neck.formed ? gap - (rupture_distance_ + eps) : gap - (neck_formation_gap_ - eps);
  } else {
    g[0] = 1.0;
  }
  g[1] = modes_.in_contact ? gap - (release_gap_ + eps) : gap - (formation_gap_ - eps);
  g[kFoldRoot] = modes_.in_contact ? 1.0 : CalcFoldFunction(gap, y[kTipVelocity]);
  g[kGapMinimumRoot] = modes_.in_contact ? y[kTipVelocity] - rest_velocity_ : 1.0;
  const double piezo_velocity = params_.piezo.ideal ? CommandRateAt(t) : y[kPiezoVelocity];
  g[kDeflectionMinimumRoot] = y[kTipVelocity] - piezo_velocity - rest_velocity_;
  return OdeStatus::kOk;
}

double SlavePlant::CalcFoldFunction(double gap, double gap_rate) const noexcept {
  return CalcTipForce(gap, gap_rate).gradient - cantilever_.stiffness();
}

int SlavePlant::ApplyRoots(std::span<const int> roots, double t, std::span<const double> y,
                           std::array<SlaveEvent, kNumRoots>* events, int* num_events) noexcept {
  *num_events = 0;
  int changed = 0;
  const double gap = y[kTipPosition];
  const double z = params_.piezo.ideal ? CommandAt(t) : y[kPiezoPosition];
  auto record = [&](SlaveEventType type, const Modes& before) {
    SlaveEvent& e = (*events)[static_cast<std::size_t>((*num_events)++)];
    e.type = type;
    e.time = t;
    e.piezo_position = z;
    e.gap_before = e.gap_after = gap;
    e.deflection_before = e.deflection_after = gap - z;
    const Modes after = modes_;
    modes_ = before;
    e.force_before = CalcTipForce(gap, y[kTipVelocity]).force;
    modes_ = after;
    e.force_after = CalcTipForce(gap, y[kTipVelocity]).force;
  };
  // The fold root is out of contact by construction: recorded first, in the mode it was found in.
  if (roots[kFoldRoot] > 0 && !modes_.in_contact) record(SlaveEventType::kFoldReached, modes_);
  if (has_neck_model_ && roots[0] != 0) {
    const Modes before = modes_;
    if (!modes_.neck.formed && roots[0] < 0) {
      modes_.neck.formed = true;
      ++changed;
      record(SlaveEventType::kNeckFormed, before);
      if (!modes_.in_contact) {
        const Modes after = modes_;
        modes_ = before;
        const double fold_before = CalcFoldFunction(gap, y[kTipVelocity]);
        modes_ = after;
        if (fold_before < 0.0 && CalcFoldFunction(gap, y[kTipVelocity]) >= 0.0) {
          record(SlaveEventType::kFoldReached, before);
        }
      }
    } else if (modes_.neck.formed && roots[0] > 0) {
      modes_.neck.formed = false;
      ++changed;
      record(SlaveEventType::kNeckRuptured, before);
    }
  }
  if (roots[1] != 0) {
    const Modes before = modes_;
    if (!modes_.in_contact && roots[1] < 0) {
      modes_.in_contact = true;
      ++changed;
      record(SlaveEventType::kContactMade, before);
    } else if (modes_.in_contact && roots[1] > 0) {
      modes_.in_contact = false;
      ++changed;
      record(SlaveEventType::kContactLost, before);
    }
  }
  return changed;
}

OdeSystem SlavePlant::MakeOdeSystem() noexcept {
  OdeSystem system;
  system.context = this;
  system.size = size_;
  system.rhs = &Rhs;
  system.jacobian = &Jac;
  system.num_roots = kNumRoots;
  system.roots = &Roots;
  return system;
}

CvodeOptions SlavePlant::MakeCvodeOptions(const DynamicSlaveOptions& o) const {
  const common::CharacteristicScales& s = common::kNanoScales;
  CvodeOptions options;
  options.method = o.use_adams ? CvodeMethod::kAdams : CvodeMethod::kBdf;
  options.relative_tolerance = o.relative_tolerance;
  options.time_scale = s.time;
  options.max_step = o.max_step;
  options.max_order = o.max_order;
  options.stability_limit_detection = o.stability_limit_detection;
  options.max_num_steps = o.max_num_steps;
  const double tip_omega = cantilever_.angular_frequency();
  options.absolute_tolerances = {o.position_tolerance, o.position_tolerance * piezo_omega_, o.position_tolerance,
                                 o.position_tolerance * tip_omega};
  options.state_scales = {s.length, s.velocity, s.length, s.velocity};
  options.state_names = {"piezo_position", "piezo_velocity", "tip_position", "tip_velocity"};
  options.root_directions = {0, 0, 1, 1, 1};
  if (size_ == 6) {
    options.absolute_tolerances.push_back(o.position_tolerance);
    options.absolute_tolerances.push_back(o.position_tolerance * cantilever_.lateral_angular_frequency());
    options.state_scales.push_back(s.length);
    options.state_scales.push_back(s.velocity);
    options.state_names.push_back("lateral_position");
    options.state_names.push_back("lateral_velocity");
  }
  return options;
}

SlaveState SlavePlant::MakeState(double t, std::span<const double> y) const noexcept {
  SlaveState s;
  s.time = t;
  s.piezo_position = params_.piezo.ideal ? CommandAt(t) : y[kPiezoPosition];
  s.piezo_velocity = params_.piezo.ideal ? CommandRateAt(t) : y[kPiezoVelocity];
  s.gap = y[kTipPosition];
  s.tip_velocity = y[kTipVelocity];
  s.deflection = s.gap - s.piezo_position;
  s.cantilever_force = cantilever_.stiffness() * s.deflection;
  const TipForce f = CalcTipForce(s.gap, s.tip_velocity);
  s.tip_sample_force = f.force;
  s.force_gradient = f.gradient;
  if (size_ == 6) {
    s.lateral_position = y[kLateralPosition];
    s.lateral_velocity = y[kLateralVelocity];
  }
  s.in_contact = modes_.in_contact;
  s.neck_formed = modes_.neck.formed;
  return s;
}

}  // namespace nanoteleop::simulation
