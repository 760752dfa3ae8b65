#include "assembly/architecture_models.h"

#include "common/physical_constants.h"
#include "common/validation.h"
#include "contact/contact_model.h"
#include "contact/contact_stiffness.h"

namespace nanoteleop::assembly {

using common::kPi;

teleop::ControllerTwoPortParams BuildControllerTwoPortParams(const config::Scenario& scenario, double alpha_p,
                                                             double alpha_f) {
  teleop::ControllerTwoPortParams p;
  p.kind = teleop::ParseControllerKind(scenario.GetChoice("controller.architecture"));
  p.alpha_p = alpha_p;
  p.alpha_f = alpha_f;
  p.master_mass = scenario.GetQuantity("master.mass");
  p.master_damping = scenario.GetQuantity("master.damping");
  p.force_lag_s = CalcForceLag(scenario);
  p.position_lag_s = CalcPositionLag(scenario);
  switch (p.kind) {
    case teleop::ControllerKind::kForceReflecting:
      p.virtual_damping = scenario.GetQuantity("controller.virtual_damping");
      break;
    case teleop::ControllerKind::kPositionPosition:
      p.master_pd_stiffness = scenario.GetQuantity("controller.master_pd_stiffness");
      p.master_pd_damping = scenario.GetQuantity("controller.master_pd_damping");
      break;
    case teleop::ControllerKind::kFourChannel:
      p.master_pd_stiffness = scenario.GetQuantity("controller.master_pd_stiffness");
      p.master_pd_damping = scenario.GetQuantity("controller.master_pd_damping");
      p.acceleration_estimate =
          teleop::ParseAccelerationEstimate(scenario.GetChoice("controller.acceleration_estimate"));
      if (p.acceleration_estimate == teleop::AccelerationEstimate::kObserver) {
        p.observer_bandwidth_hz = scenario.GetQuantity("controller.observer_bandwidth");
      }
      break;
    case teleop::ControllerKind::kVirtualCoupling:
      p.coupling_stiffness = scenario.GetQuantity("controller.coupling_stiffness");
      p.coupling_damping = scenario.GetQuantity("controller.coupling_damping");
      break;
  }
  return p;
}

teleop::StabilityBoundsParams BuildStabilityBoundsParams(const config::Scenario& scenario) {
  teleop::StabilityBoundsParams p;
  p.master_mass = scenario.GetQuantity("master.mass");
  p.master_damping = scenario.GetQuantity("master.damping");
  p.operator_mass = scenario.GetQuantity("operator.mass");
  p.operator_damping = scenario.GetQuantity("operator.damping");
  p.operator_stiffness = scenario.GetQuantity("operator.stiffness");
  p.loop_period_s = 1.0 / scenario.GetQuantity("loop.rate");
  p.force_lag_s = CalcForceLag(scenario);
  return p;
}

double CalcForceLag(const config::Scenario& scenario) {
  return 1.0 / (2 * kPi * scenario.GetQuantity("controller.force_filter_cutoff"));
}

double CalcPositionLag(const config::Scenario& scenario) {
  return scenario.GetBoolean("piezo.z.ideal") ? 0.0
                                               : 1.0 / (2 * kPi * scenario.GetQuantity("piezo.z.natural_frequency"));
}

ContactEnvironment CalcContactEnvironment(const config::Scenario& scenario, const SlaveSetup& slave) {
  const auto& contact = slave.interaction.params.contact;
  const double load = scenario.GetQuantity("analysis.contact_load");
  const std::optional<contact::ContactOperatingPoint> point = contact::CalcContactAtLoad(contact, load);
  if (!point) {
    scenario.Fail("analysis.contact_load",
                  "must be above the pull-off force of interaction.contact.model = " +
                      std::string(contact::ContactModelName(contact.model)) + " (" +
                      common::FormatQuantity(contact::CalcPullOffForce(contact), "N") + "): there is no contact");
  }
  ContactEnvironment environment;
  environment.cantilever_stiffness = slave.slave.cantilever.stiffness;
  environment.contact_load = load;
  environment.contact_radius = point->contact_radius;
  environment.contact_stiffness = point->stiffness;
  const double k_c = environment.cantilever_stiffness;
  const double k_n = environment.contact_stiffness;
  environment.stiffness = k_c * k_n / (k_c + k_n);
  return environment;
}

}  // namespace nanoteleop::assembly
