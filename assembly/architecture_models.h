#pragma once
/// Scenario → the values of the controller two-port and its stability bounds (teleop/controller_two_port.h,
/// docs/models.md §9.3, §9.4, §10.2), and the contact environment the hand feels. Shared by `nanoteleop analyze`
/// (docs/analyze.md) and the stability_map experiment (runner/stability_map.h).
///
/// Keys used: controller.architecture and its gains (controller.*), master.mass, master.damping, operator.mass,
/// operator.damping, operator.stiffness, loop.rate, controller.force_filter_cutoff, piezo.z.ideal,
/// piezo.z.natural_frequency, analysis.contact_load.
///
/// Environment (docs/models.md §9.2): the hand feels the cantilever in series with the contact,
///     k_e = k_c·k_n/(k_c + k_n)  (N/m);  felt stiffness K = α_f·α_p·k_e (N/m at the hand),
/// with k_n = dF/dδ of interaction.contact.model at the operating load F = analysis.contact_load on the
/// load-stable branch (contact/contact_stiffness.h: Hertz and DMT 2E*a, JKR and Maugis–Dugdale the slope of their
/// load–indentation curves). The same load for every model: at zero load Hertz has no contact and no stiffness.
/// The bounds themselves are stated in teleop/controller_two_port.h.

#include "assembly/slave_setup.h"
#include "config/scenario.h"
#include "teleop/controller_two_port.h"

namespace nanoteleop::assembly {

/// controller.architecture and its gains, master.mass, master.damping, with the lags of CalcForceLag and
/// CalcPositionLag, at scale factors α_p, α_f (one axis).
teleop::ControllerTwoPortParams BuildControllerTwoPortParams(const config::Scenario& scenario, double alpha_p,
                                                             double alpha_f);
/// master.mass, master.damping, operator.mass, operator.damping, operator.stiffness, loop.rate and the force lag.
teleop::StabilityBoundsParams BuildStabilityBoundsParams(const config::Scenario& scenario);

/// τ_f = 1/(2π·controller.force_filter_cutoff), s.
double CalcForceLag(const config::Scenario& scenario);
/// τ_p = 1/(2π·piezo.z.natural_frequency), s; 0 for piezo.z.ideal.
double CalcPositionLag(const config::Scenario& scenario);

struct ContactEnvironment {
  double cantilever_stiffness = 0.0;  ///< k_c, N/m
  double contact_load = 0.0;          ///< F = analysis.contact_load, N
  double contact_radius = 0.0;        ///< a at F, m
  double contact_stiffness = 0.0;     ///< k_n = dF/dδ at F, N/m
  double stiffness = 0.0;             ///< k_e = k_c·k_n/(k_c + k_n), N/m
};
/// The environment of `slave` (built from `scenario`) at analysis.contact_load. Throws config::ScenarioError on
/// analysis.contact_load when the load is at or below the contact model's pull-off force.
ContactEnvironment CalcContactEnvironment(const config::Scenario& scenario, const SlaveSetup& slave);

}  // namespace nanoteleop::assembly
