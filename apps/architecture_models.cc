#include "apps/architecture_models.h"

#include "common/physical_constants.h"
#include "common/validation.h"
#include "contact/contact_model.h"
#include "contact/contact_stiffness.h"

namespace nanoteleop::apps {

using common::kPi;

Architecture MakeArchitecture(const config::Scenario& scenario, double alpha_p, double alpha_f, double force_lag,
                              double position_lag) {
  const std::string& name = scenario.GetChoice("controller.architecture");
  const double m_m = scenario.GetQuantity("master.mass");
  const double b_m = scenario.GetQuantity("master.damping");
  Architecture a;
  if (name == "force_reflecting") {
    teleop::ForceReflectingModel model;
    model.alpha_p = alpha_p;
    model.alpha_f = alpha_f;
    model.master_mass = m_m;
    model.master_damping = b_m;
    model.virtual_damping = scenario.GetQuantity("controller.virtual_damping");
    model.force_lag_s = force_lag;
    // The AFM piezo is a near-ideal position source behind its own closed loop (models.md §9.3(a)).
    model.ideal_position_slave = true;
    model.position_lag_s = position_lag;
    a.h = teleop::AsHybridFunction(model);
    a.poles = teleop::CalcPoleCondition(model);
    a.rendered_damping = a.loop_damping = model.virtual_damping;
  } else if (name == "position_position") {
    teleop::PositionPositionModel model;
    model.alpha_p = alpha_p;
    model.master_mass = m_m;
    model.master_damping = b_m;
    model.master_pd_stiffness = scenario.GetQuantity("controller.master_pd_stiffness");
    model.master_pd_damping = scenario.GetQuantity("controller.master_pd_damping");
    a.h = teleop::AsHybridFunction(model);
    a.poles = teleop::CalcPoleCondition(model);
    a.rendered_damping = a.loop_damping = model.master_pd_damping;
  } else if (name == "four_channel") {
    teleop::FourChannelModel model;
    model.alpha_p = alpha_p;
    model.alpha_f = alpha_f;
    model.master_mass = m_m;
    model.master_damping = b_m;
    model.master_pd_stiffness = scenario.GetQuantity("controller.master_pd_stiffness");
    model.master_pd_damping = scenario.GetQuantity("controller.master_pd_damping");
    model.force_lag_s = force_lag;
    a.h = teleop::AsHybridFunction(model);
    a.poles = teleop::CalcPoleCondition(model);
    a.rendered_damping = a.loop_damping = model.master_pd_damping;
  } else {
    teleop::VirtualCouplingModel model;
    model.alpha_p = alpha_p;
    model.alpha_f = alpha_f;
    model.master_mass = m_m;
    model.master_damping = b_m;
    model.coupling_stiffness = scenario.GetQuantity("controller.coupling_stiffness");
    model.coupling_damping = scenario.GetQuantity("controller.coupling_damping");
    model.force_lag_s = force_lag;
    a.h = teleop::AsHybridFunction(model);
    a.poles = teleop::CalcPoleCondition(model);
    a.rendered_damping = a.loop_damping = model.coupling_damping;
  }
  return a;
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

StabilityBounds CalcStabilityBounds(const config::Scenario& scenario, const Architecture& architecture) {
  const double period = 1.0 / scenario.GetQuantity("loop.rate");
  const double m_m = scenario.GetQuantity("master.mass");
  const double b_m = scenario.GetQuantity("master.damping");
  StabilityBounds bounds;
  bounds.colgate_schenkel_max_stiffness =
      teleop::CalcColgateSchenkelMaxStiffness(b_m, period, architecture.rendered_damping);
  // Coupled stability (scheme (a) model): hand + device mass and damping, first-order lag = force filter + one tick.
  const double lag = CalcForceLag(scenario) + period;
  bounds.coupled = teleop::CalcCoupledStabilityInterval(
      scenario.GetQuantity("operator.mass") + m_m,
      scenario.GetQuantity("operator.damping") + b_m + architecture.loop_damping,
      scenario.GetQuantity("operator.stiffness"), lag);
  return bounds;
}

}  // namespace nanoteleop::apps
