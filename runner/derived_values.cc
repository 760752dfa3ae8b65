#include "runner/derived_values.h"

#include <cmath>
#include <cstdio>

#include "assembly/slave_setup.h"
#include "common/physical_constants.h"
#include "common/validation.h"
#include "contact/tip_sample_contact.h"
#include "runner/experiment_kinds.h"

namespace nanoteleop::runner {
namespace {

std::string Degrees(double radians) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g deg", radians * 180.0 / common::kPi);
  return text;
}

}  // namespace

void NoteIfAuto(const config::Scenario& scenario, DerivedValueNotes& notes, const std::string& key, std::string text) {
  if (scenario.GetRawText(key) == "auto") notes[key] = "= " + std::move(text);
}

DerivedValueNotes DescribeDerivedValues(const config::Scenario& scenario) {
  DerivedValueNotes notes;
  FindExperimentKind(scenario).describe_derived_values(scenario, notes);
  return notes;
}

void DescribeSlavePlantValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  NoteSlavePlantValues(scenario, assembly::BuildSlaveSetup(scenario), notes);
}

void NoteSlavePlantValues(const config::Scenario& scenario, const assembly::SlaveSetup& setup,
                          DerivedValueNotes& notes) {
  const auto note = [&](const char* key, std::string text) { NoteIfAuto(scenario, notes, key, std::move(text)); };
  const auto quantity = [&](const char* key, double value, const char* unit) {
    note(key, common::FormatQuantity(value, unit));
  };
  const assembly::InteractionSetup& interaction = setup.interaction;
  quantity("tip.youngs_modulus", interaction.tip_youngs_modulus, "Pa");
  quantity("tip.poisson_ratio", interaction.tip_poisson_ratio, "");
  quantity("sample.youngs_modulus", interaction.sample_youngs_modulus, "Pa");
  quantity("sample.poisson_ratio", interaction.sample_poisson_ratio, "");
  note("sample.radius", "flat sample");
  quantity("interaction.van_der_waals.hamaker_constant", interaction.hamaker_constant, "J");
  quantity("interaction.contact.reduced_modulus", interaction.reduced_modulus, "Pa");
  quantity("interaction.contact.work_of_adhesion", interaction.work_of_adhesion, "J/m^2");
  const auto& capillary = setup.slave.tip_sample.interaction.capillary;
  note("interaction.capillary.contact_angle",
       capillary.tip_contact_angle == capillary.sample_contact_angle
           ? Degrees(capillary.tip_contact_angle)
           : Degrees(capillary.tip_contact_angle) + " (tip), " + Degrees(capillary.sample_contact_angle) +
                 " (sample)");
  note("interaction.capillary.asperity_radius", "smooth sphere (no asperity)");
  if (setup.slave.tip_sample.interaction.capillary_enabled) {
    const contact::TipSampleContact model(setup.slave.tip_sample);
    if (const nanophysics::CapillaryModel* neck = model.interaction().capillary()) {
      quantity("interaction.capillary.rupture_distance", neck->rupture_distance(), "m");
    }
  }
  quantity("cantilever.stiffness", setup.slave.cantilever.stiffness, "N/m");
  quantity("cantilever.resonance_frequency", setup.slave.cantilever.resonance_frequency, "Hz");
}

}  // namespace nanoteleop::runner
