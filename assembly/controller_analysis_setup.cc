#include "assembly/controller_analysis_setup.h"

#include "assembly/slave_setup.h"
#include "teleop/master_control.h"

namespace nanoteleop::assembly {

ControllerAnalysisSetup BuildControllerAnalysisSetup(const config::Scenario& scenario) {
  const SlaveSetup slave = BuildSlaveSetup(scenario);
  ControllerAnalysisSetup setup;
  teleop::ControllerAnalysisParams& p = setup.params;
  const double rate = scenario.GetQuantity("loop.rate");
  p.band_min_hz = scenario.GetQuantity("analysis.band_min");
  p.band_max_hz = scenario.GetQuantity("analysis.band_max");
  if (!(p.band_max_hz > p.band_min_hz)) scenario.Fail("analysis.band_max", "must be above analysis.band_min");
  if (!(p.band_max_hz < rate / 2)) scenario.Fail("analysis.band_max", "must be below the Nyquist frequency loop.rate/2");

  setup.environment = CalcContactEnvironment(scenario, slave);
  p.environment_stiffness = setup.environment.stiffness;
  p.two_port = BuildControllerTwoPortParams(scenario, scenario.GetQuantity("scaling.position"),
                                            scenario.GetQuantity("scaling.force"));
  p.bounds = BuildStabilityBoundsParams(scenario);
  p.coulomb_friction_N = scenario.GetQuantity("master.coulomb_friction");
  p.encoder_resolution_m = scenario.GetQuantity("master.encoder_resolution");

  teleop::ZWidthParams& z_width = p.z_width;
  z_width.mode = teleop::ParseMasterControlMode(scenario.GetChoice("master.control_mode"));
  z_width.device_mass = scenario.GetQuantity("master.mass");
  z_width.device_damping = scenario.GetQuantity("master.damping");
  z_width.sample_period_s = 1.0 / rate;
  z_width.force_gain = scenario.GetQuantity("master.force_gain");
  z_width.virtual_mass = scenario.GetQuantity("master.admittance.virtual_mass");
  z_width.virtual_damping = scenario.GetQuantity("master.admittance.virtual_damping");
  z_width.inner_stiffness = scenario.GetQuantity("master.admittance.inner_stiffness");
  z_width.inner_damping = scenario.GetQuantity("master.admittance.inner_damping");
  return setup;
}

}  // namespace nanoteleop::assembly
