#pragma once
/// Scenario → tip–sample interaction parameters (tip.*, sample.*, environment.*, interaction.* keys), with the
/// values it derived from `auto` (the elastic constants and contact angles from the materials, Hamaker constant,
/// reduced modulus, work of adhesion).

#include <string>
#include <vector>

#include "config/scenario.h"
#include "contact/tip_sample_contact.h"

namespace nanoteleop::assembly {

/// The physics a scenario describes, with the values that were derived ("auto") recorded for the summary.
struct InteractionSetup {
  contact::TipSampleContactParams params;
  std::string tip_material;
  std::string sample_material;
  double hamaker_constant = 0.0;   ///< J
  double reduced_modulus = 0.0;    ///< Pa
  double work_of_adhesion = 0.0;   ///< J/m²
  double effective_radius = 0.0;   ///< m
  double tip_youngs_modulus = 0.0;     ///< Pa, tip.youngs_modulus or (auto) the tip material's
  double tip_poisson_ratio = 0.0;      ///< tip.poisson_ratio or (auto) the tip material's
  double sample_youngs_modulus = 0.0;  ///< Pa, sample.youngs_modulus or (auto) the sample material's
  double sample_poisson_ratio = 0.0;   ///< sample.poisson_ratio or (auto) the sample material's
};

/// Maps scenario keys to model parameters and validates them. Throws config::ScenarioError naming the key.
InteractionSetup BuildInteractionSetup(const config::Scenario& scenario);

/// Validity warnings for an interaction evaluated at gaps up to `max_gap` (m) — decided once per run from the run's
/// gap range: the proximity electrostatic law beyond d = R/5 (nanophysics/electrostatic.h), when electrostatics is
/// enabled. Empty when none apply. Commands print each as "nanoteleop: warning: …" on stderr and list them under
/// `warnings` in their JSON / summary.json.
std::vector<std::string> CalcInteractionWarnings(const contact::TipSampleContactParams& params, double max_gap);

/// A few lines describing the derived quantities (A, E*, W, Kelvin radius, neck gaps, pull-off), with units.
std::string DescribeInteraction(const InteractionSetup& setup, const contact::TipSampleContact& model);

}  // namespace nanoteleop::assembly
