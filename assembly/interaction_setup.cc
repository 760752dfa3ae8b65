#include "assembly/interaction_setup.h"

#include <sstream>
#include <stdexcept>

#include "common/quantity.h"
#include "common/validation.h"
#include "nanophysics/hamaker.h"
#include "nanophysics/materials.h"

namespace nanoteleop::assembly {
namespace {

using common::FormatQuantity;
const nanophysics::Material& MaterialOrFail(const config::Scenario& scenario, std::string_view key) {
  const std::string& name = scenario.GetText(key);
  try {
    return nanophysics::FindMaterial(name);
  } catch (const common::ValidationError& error) {
    std::string reason = error.what();
    // The material table's message starts with `unknown material "x"; known: …`; keep the list.
    const auto known = reason.find("known:");
    scenario.Fail(key, known == std::string::npos ? "unknown material" : "unknown material; " + reason.substr(known));
  }
}

double ModulusOrFail(const config::Scenario& scenario, std::string_view key, const nanophysics::Material& material) {
  if (const auto given = scenario.GetQuantityOrAuto(key)) return *given;
  if (!(material.youngs_modulus > 0)) {
    scenario.Fail(key, std::string("material ") + std::string(material.name) +
                           " has no elastic modulus; give the modulus explicitly");
  }
  return material.youngs_modulus;
}

}  // namespace

InteractionSetup BuildInteractionSetup(const config::Scenario& scenario) {
  InteractionSetup setup;
  const auto& tip = MaterialOrFail(scenario, "tip.material");
  const auto& sample = MaterialOrFail(scenario, "sample.material");
  setup.tip_material = std::string(tip.name);
  setup.sample_material = std::string(sample.name);

  const double tip_radius = scenario.GetQuantity("tip.radius");
  const auto sample_radius = scenario.GetQuantityOrAuto("sample.radius");
  const double a0 = scenario.GetQuantity("interaction.contact.intermolecular_distance");
  setup.hamaker_constant = scenario.GetQuantityOrAuto("interaction.van_der_waals.hamaker_constant")
                               .value_or(nanophysics::CalcCombinedHamakerConstant(tip, sample));
  setup.effective_radius = sample_radius ? contact::CalcEffectiveRadius(tip_radius, *sample_radius) : tip_radius;

  // --- long-range terms ---
  auto& interaction = setup.params.interaction;
  interaction.short_range = nanophysics::ShortRangeModel::kNone;
  auto& vdw = interaction.van_der_waals;
  const std::string& geometry = scenario.GetChoice("interaction.van_der_waals.model");
  vdw.geometry = nanophysics::ParseVanDerWaalsGeometry(geometry);
  vdw.hamaker_constant = setup.hamaker_constant;
  vdw.cylinder_length = scenario.GetQuantity("tip.cylinder_length");
  vdw.cone_half_angle = scenario.GetQuantity("tip.cone_half_angle");
  vdw.retarded = scenario.GetBoolean("interaction.van_der_waals.retarded");
  vdw.retardation_wavelength = scenario.GetQuantity("interaction.van_der_waals.retardation_wavelength");
  if (vdw.geometry == nanophysics::VanDerWaalsGeometry::kSphereSphere) {
    if (!sample_radius) scenario.Fail("sample.radius", "must be set when interaction.van_der_waals.model is sphere_sphere");
    vdw.second_radius = *sample_radius;
  }
  if (vdw.retarded && vdw.geometry != nanophysics::VanDerWaalsGeometry::kSpherePlane &&
      vdw.geometry != nanophysics::VanDerWaalsGeometry::kSphereSphere) {
    scenario.Fail("interaction.van_der_waals.retarded", "retardation applies to sphere_plane and sphere_sphere only");
  }

  interaction.capillary_enabled = scenario.GetBoolean("interaction.capillary.enabled");
  auto& capillary = interaction.capillary;
  const auto contact_angle = scenario.GetQuantityOrAuto("interaction.capillary.contact_angle");
  capillary.tip_contact_angle = contact_angle.value_or(tip.water_contact_angle);
  capillary.sample_contact_angle = contact_angle.value_or(sample.water_contact_angle);
  capillary.surface_tension = scenario.GetQuantity("interaction.capillary.surface_tension");
  capillary.molar_volume = scenario.GetQuantity("interaction.capillary.molar_volume");
  capillary.temperature = scenario.GetQuantity("environment.temperature");
  capillary.relative_humidity = scenario.GetQuantity("environment.relative_humidity");
  capillary.rupture_distance = scenario.GetQuantityOrAuto("interaction.capillary.rupture_distance").value_or(0.0);
  capillary.distance_law = nanophysics::ParseCapillaryDistanceLaw(scenario.GetChoice("interaction.capillary.distance_law"));
  capillary.asperity_radius = scenario.GetQuantityOrAuto("interaction.capillary.asperity_radius").value_or(0.0);
  capillary.asperity_height = scenario.GetQuantity("interaction.capillary.asperity_height");

  interaction.electrostatic_enabled = scenario.GetBoolean("interaction.electrostatic.enabled");
  auto& electrostatic = interaction.electrostatic;
  electrostatic.geometry = nanophysics::ParseElectrostaticGeometry(scenario.GetChoice("interaction.electrostatic.model"));
  electrostatic.bias_voltage = scenario.GetQuantity("interaction.electrostatic.bias");
  electrostatic.contact_potential = scenario.GetQuantity("interaction.electrostatic.contact_potential");
  electrostatic.relative_permittivity = scenario.GetQuantity("interaction.electrostatic.relative_permittivity");
  interaction.viscous.sample_viscosity = scenario.GetQuantity("interaction.contact.viscosity");
  interaction.viscous_enabled = interaction.viscous.sample_viscosity > 0.0;
  interaction.SetTipRadius(tip_radius);
  interaction.SetContactDistance(a0);

  // --- contact law ---
  const double tip_modulus = setup.tip_youngs_modulus = ModulusOrFail(scenario, "tip.youngs_modulus", tip);
  const double sample_modulus = setup.sample_youngs_modulus = ModulusOrFail(scenario, "sample.youngs_modulus", sample);
  const double tip_poisson = setup.tip_poisson_ratio =
      scenario.GetQuantityOrAuto("tip.poisson_ratio").value_or(tip.poisson_ratio);
  const double sample_poisson = setup.sample_poisson_ratio =
      scenario.GetQuantityOrAuto("sample.poisson_ratio").value_or(sample.poisson_ratio);
  setup.reduced_modulus = scenario.GetQuantityOrAuto("interaction.contact.reduced_modulus")
                              .value_or(contact::CalcReducedModulus(tip_modulus, tip_poisson, sample_modulus, sample_poisson));
  const auto given_work = scenario.GetQuantityOrAuto("interaction.contact.work_of_adhesion");
  if (given_work) {
    setup.work_of_adhesion = *given_work;
  } else {
    // A ≤ 0 (repulsive across a medium) gives no adhesion.
    setup.work_of_adhesion =
        setup.hamaker_constant > 0 ? nanophysics::CalcWorkOfAdhesion(setup.hamaker_constant, a0) : 0.0;
  }
  auto& contact = setup.params.contact;
  contact.model = contact::ParseContactModel(scenario.GetChoice("interaction.contact.model"));
  contact.reduced_modulus = setup.reduced_modulus;
  contact.effective_radius = setup.effective_radius;
  contact.work_of_adhesion = setup.work_of_adhesion;
  contact.effective_shear_modulus =
      contact::CalcEffectiveShearModulus(tip_modulus, tip_poisson, sample_modulus, sample_poisson);
  contact.equilibrium_separation = scenario.GetQuantity("interaction.contact.equilibrium_separation");
  return setup;
}

std::vector<std::string> CalcInteractionWarnings(const contact::TipSampleContactParams& params, double max_gap) {
  std::vector<std::string> warnings;
  if (params.interaction.electrostatic_enabled) {
    if (auto warning = nanophysics::CalcProximityElectrostaticWarning(params.interaction.electrostatic, max_gap)) {
      warnings.push_back(std::move(*warning));
    }
  }
  return warnings;
}

std::string DescribeInteraction(const InteractionSetup& setup, const contact::TipSampleContact& model) {
  std::ostringstream text;
  const auto& contact = setup.params.contact;
  text << setup.tip_material << " tip (R = " << FormatQuantity(setup.params.interaction.van_der_waals.tip_radius, "m")
       << ") on " << setup.sample_material << ": A = " << FormatQuantity(setup.hamaker_constant, "J")
       << ", E* = " << FormatQuantity(setup.reduced_modulus, "Pa") << ", W = " << FormatQuantity(setup.work_of_adhesion, "J/m^2")
       << ", a0 = " << FormatQuantity(model.contact_gap(), "m") << "\n";
  text << "contact model " << contact::ContactModelName(contact.model);
  if (contact.work_of_adhesion > 0) {
    const double lambda = contact::CalcMaugisParameter(contact);
    text << " (Maugis parameter " << common::FormatQuantity(lambda, "") << ": "
         << contact::AdhesionRegimeName(contact::ClassifyAdhesionRegime(lambda)) << " regime recommended)";
  }
  text << "; adhesion pull-off " << FormatQuantity(-model.adhesion_pull_off_force(), "N") << "\n";
  if (model.release_gap() > model.formation_gap()) {
    text << "contact forms below " << FormatQuantity(model.formation_gap(), "m") << " (indentation there "
         << FormatQuantity(model.formation_indentation(), "m") << "), its neck breaks at "
         << FormatQuantity(model.release_gap(), "m") << "\n";
  }
  if (const auto* capillary = model.interaction().capillary()) {
    text << "capillary: Kelvin radius " << FormatQuantity(capillary->kelvin_radius(), "m");
    if (capillary->can_form_neck()) {
      text << ", neck forms below " << FormatQuantity(capillary->formation_gap(), "m") << ", ruptures at "
           << FormatQuantity(capillary->rupture_distance(), "m") << ", meniscus force at contact "
           << FormatQuantity(capillary->contact_force(), "N");
      if (capillary->params().has_asperity()) {
        text << " (rough tip: " << FormatQuantity(capillary->params().asperity_radius, "m") << " asperity protruding "
             << FormatQuantity(capillary->params().asperity_height, "m") << ")";
      }
    } else {
      text << ", no attractive neck (contact angles too large)";
    }
    text << "\n";
  }
  return text.str();
}

}  // namespace nanoteleop::assembly
