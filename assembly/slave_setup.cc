#include "assembly/slave_setup.h"

#include <cmath>

#include "actuators/cantilever_beam.h"
#include "actuators/cantilever_dynamics.h"
#include "common/validation.h"
#include "nanophysics/materials.h"

namespace nanoteleop::assembly {

SlaveSetup BuildSlaveSetup(const config::Scenario& scenario) {
  SlaveSetup setup;
  setup.interaction = BuildInteractionSetup(scenario);
  setup.slave.tip_sample = setup.interaction.params;

  const auto length = scenario.GetQuantityOrAuto("cantilever.length");
  const auto width = scenario.GetQuantityOrAuto("cantilever.width");
  const auto thickness = scenario.GetQuantityOrAuto("cantilever.thickness");
  const auto stiffness = scenario.GetQuantityOrAuto("cantilever.stiffness");
  const auto resonance = scenario.GetQuantityOrAuto("cantilever.resonance_frequency");
  const double quality = scenario.GetQuantity("cantilever.quality_factor");
  const int geometry_given = (length ? 1 : 0) + (width ? 1 : 0) + (thickness ? 1 : 0);
  auto& cantilever = setup.slave.cantilever;
  if (geometry_given > 0) {
    if (geometry_given < 3) {
      const char* missing = !length ? "cantilever.length" : !width ? "cantilever.width" : "cantilever.thickness";
      scenario.Fail(missing, "must be given together with the other beam dimensions (length, width, thickness)");
    }
    if (stiffness) scenario.Fail("cantilever.stiffness", "give either cantilever.stiffness or the beam geometry, not both");
    if (resonance) {
      scenario.Fail("cantilever.resonance_frequency",
                    "give either cantilever.resonance_frequency or the beam geometry, not both");
    }
    const auto& material = nanophysics::FindMaterial(scenario.GetText("cantilever.material"));
    actuators::CantileverBeamParams beam;
    beam.length = *length;
    beam.width = *width;
    beam.thickness = *thickness;
    beam.youngs_modulus = material.youngs_modulus;
    beam.poisson_ratio = material.poisson_ratio;
    beam.density = material.density;
    beam.tip_height = scenario.GetQuantity("cantilever.tip_height");
    cantilever = actuators::MakeCantileverDynamicsParams(beam, quality, cantilever.lateral_quality_factor);
    setup.cantilever_from_geometry = true;
  } else {
    cantilever.stiffness = stiffness.value_or(0.2);
    cantilever.resonance_frequency = resonance.value_or(13e3);
    cantilever.quality_factor = quality;
  }

  setup.slave.piezo.ideal = scenario.GetBoolean("piezo.z.ideal");
  setup.slave.piezo.natural_frequency = scenario.GetQuantity("piezo.z.natural_frequency");
  setup.slave.piezo.damping_ratio = scenario.GetQuantity("piezo.z.damping_ratio");
  setup.kind = scenario.GetChoice("slave.model") == "dynamic" ? simulation::SlaveModelKind::kDynamic
                                                               : simulation::SlaveModelKind::kQuasiStatic;
  return setup;
}

simulation::ForceCurveParams BuildForceCurveParams(const config::Scenario& scenario) {
  simulation::ForceCurveParams params;
  params.start = scenario.GetQuantity("force_curve.start");
  params.end = scenario.GetQuantity("force_curve.end");
  params.trigger_force = scenario.GetQuantityOrAuto("force_curve.trigger_force");
  params.retract_end = scenario.GetQuantityOrAuto("force_curve.retract_end").value_or(params.start);
  params.speed = scenario.GetQuantity("force_curve.speed");
  if (!(params.end < params.start)) {
    scenario.Fail("force_curve.end", "must be below force_curve.start (" +
                                         common::FormatQuantity(params.start, "m") + ")");
  }
  if (!(params.retract_end > params.end)) {
    scenario.Fail("force_curve.retract_end",
                  "must be above force_curve.end (" + common::FormatQuantity(params.end, "m") + ")");
  }
  // Default: a logged sample every 0.05 nm of piezo travel; the slave advances once per sample.
  params.output_interval = scenario.GetQuantityOrAuto("force_curve.output_interval").value_or(0.05e-9 / params.speed);
  params.tick = params.output_interval;
  return params;
}

}  // namespace nanoteleop::assembly
