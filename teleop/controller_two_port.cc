#include "teleop/controller_two_port.h"

#include "common/physical_constants.h"

namespace nanoteleop::teleop {

namespace {

template <typename Model>
ControllerTwoPort AsTwoPort(const Model& model, double damping) {
  ControllerTwoPort two_port;
  two_port.h = AsHybridFunction(model);
  two_port.poles = CalcPoleCondition(model);
  two_port.rendered_damping = two_port.loop_damping = damping;
  return two_port;
}

}  // namespace

ControllerTwoPort MakeControllerTwoPort(const ControllerTwoPortParams& p) {
  switch (p.kind) {
    case ControllerKind::kForceReflecting: {
      ForceReflectingModel model;
      model.alpha_p = p.alpha_p;
      model.alpha_f = p.alpha_f;
      model.master_mass = p.master_mass;
      model.master_damping = p.master_damping;
      model.virtual_damping = p.virtual_damping;
      model.force_lag_s = p.force_lag_s;
      // The AFM piezo is a near-ideal position source behind its own closed loop (docs/models.md §9.3(a)).
      model.ideal_position_slave = true;
      model.position_lag_s = p.position_lag_s;
      return AsTwoPort(model, model.virtual_damping);
    }
    case ControllerKind::kPositionPosition: {
      PositionPositionModel model;
      model.alpha_p = p.alpha_p;
      model.master_mass = p.master_mass;
      model.master_damping = p.master_damping;
      model.master_pd_stiffness = p.master_pd_stiffness;
      model.master_pd_damping = p.master_pd_damping;
      ControllerTwoPort two_port = AsTwoPort(model, model.master_pd_damping);
      two_port.coupling_stiffness = model.master_pd_stiffness;
      return two_port;
    }
    case ControllerKind::kFourChannel: {
      FourChannelModel model;
      model.alpha_p = p.alpha_p;
      model.alpha_f = p.alpha_f;
      model.master_mass = p.master_mass;
      model.master_damping = p.master_damping;
      model.master_pd_stiffness = p.master_pd_stiffness;
      model.master_pd_damping = p.master_pd_damping;
      model.force_lag_s = p.force_lag_s;
      if (p.acceleration_estimate == AccelerationEstimate::kObserver) {
        model.slave_force_observer_rad_s = 2.0 * common::kPi * p.observer_bandwidth_hz;
        return AsTwoPort(model, 0.0);
      }
      return AsTwoPort(model, model.master_pd_damping);
    }
    case ControllerKind::kVirtualCoupling:
      break;
  }
  VirtualCouplingModel model;
  model.alpha_p = p.alpha_p;
  model.alpha_f = p.alpha_f;
  model.master_mass = p.master_mass;
  model.master_damping = p.master_damping;
  model.coupling_stiffness = p.coupling_stiffness;
  model.coupling_damping = p.coupling_damping;
  model.force_lag_s = p.force_lag_s;
  ControllerTwoPort two_port = AsTwoPort(model, model.coupling_damping);
  two_port.coupling_stiffness = model.coupling_stiffness;
  return two_port;
}

double CalcFeltStiffness(const ControllerTwoPort& two_port, double scaled_environment_stiffness) {
  const double k_c = two_port.coupling_stiffness;
  if (k_c <= 0.0) return scaled_environment_stiffness;
  return k_c * scaled_environment_stiffness / (k_c + scaled_environment_stiffness);
}

std::optional<double> CalcMaxScaledStiffness(const ControllerTwoPort& two_port, double max_felt_stiffness) {
  const double k_c = two_port.coupling_stiffness;
  if (k_c <= 0.0) return max_felt_stiffness;
  if (k_c <= max_felt_stiffness) return std::nullopt;
  return max_felt_stiffness * k_c / (k_c - max_felt_stiffness);
}

StabilityBounds CalcStabilityBounds(const StabilityBoundsParams& p, const ControllerTwoPort& two_port) {
  StabilityBounds bounds;
  bounds.colgate_schenkel_max_stiffness =
      CalcColgateSchenkelMaxStiffness(p.master_damping, p.loop_period_s, two_port.rendered_damping);
  // Coupled stability (scheme (a) model): hand + device mass and damping, first-order lag = force filter + one tick.
  bounds.coupled = CalcCoupledStabilityInterval(p.operator_mass + p.master_mass,
                                                p.operator_damping + p.master_damping + two_port.loop_damping,
                                                p.operator_stiffness, p.force_lag_s + p.loop_period_s);
  return bounds;
}

}  // namespace nanoteleop::teleop
