#include "nanophysics/tip_sample_interaction.h"

#include <string>

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::nanophysics {
namespace {

constexpr common::NameTable<ShortRangeModel, 3> kShortRangeNames = {{
    {ShortRangeModel::kNone, "none"},
    {ShortRangeModel::kDmtM, "dmt_m"},
    {ShortRangeModel::kLennardJones, "lennard_jones"},
}};

/// Requires `value == reference` for a field duplicated in a sub-struct.
void RequireSame(const common::Validator& v, std::string_view field, double value, std::string_view reference_field,
                 double reference) {
  v.Require(value == reference, field, value, "m",
            "= " + std::string(reference_field) + " (" + common::FormatQuantity(reference, "m") + ")");
}

}  // namespace

std::string_view ToString(ShortRangeModel model) { return common::NameOf(kShortRangeNames, model); }

ShortRangeModel ParseShortRangeModel(std::string_view name) {
  return common::ParseName(kShortRangeNames, "tip_sample_interaction.short_range", name);
}

double CalcDmtPullOffForce(double hamaker_constant, double tip_radius, double contact_distance) {
  return hamaker_constant * tip_radius / (6.0 * contact_distance * contact_distance);
}

double CalcLennardJonesEquilibriumGap(double sigma) { return sigma / std::pow(30.0, 1.0 / 6.0); }

double CalcDebyeLength(double ionic_strength, double relative_permittivity, double temperature) {
  const double e = common::kElementaryCharge;
  return std::sqrt(relative_permittivity * common::kVacuumPermittivity * common::kBoltzmann * temperature /
                   (2.0 * common::kAvogadro * e * e * ionic_strength));
}

double CalcDebyeLengthWater25C(double ionic_strength) {
  // I in mol/L = ionic_strength / 1000.
  return 0.304e-9 / std::sqrt(ionic_strength / 1000.0);
}

void DoubleLayerParams::ValidateOrThrow() const {
  const common::Validator v("double_layer");
  v.Finite("tip_charge_density", tip_charge_density, "C/m^2");
  v.Finite("sample_charge_density", sample_charge_density, "C/m^2");
  v.Positive("debye_length", debye_length, "m");
  v.Finite("relative_permittivity", relative_permittivity, "")
      .Require(relative_permittivity >= 1.0, "relative_permittivity", relative_permittivity, "", ">= 1");
}

void ViscousContactParams::ValidateOrThrow() const {
  common::Validator("viscous_contact").NonNegative("sample_viscosity", sample_viscosity, "Pa*s");
}

void TipSampleInteractionParams::SetTipRadius(double radius) {
  van_der_waals.tip_radius = radius;
  capillary.tip_radius = radius;
  electrostatic.tip_radius = radius;
}

void TipSampleInteractionParams::SetContactDistance(double contact_distance) {
  van_der_waals.cutoff_distance = contact_distance;
  capillary.contact_distance = contact_distance;
  electrostatic.cutoff_distance = contact_distance;
}

void TipSampleInteractionParams::ValidateOrThrow() const {
  van_der_waals.ValidateOrThrow();
  const common::Validator v("tip_sample_interaction");
  const double R = van_der_waals.tip_radius;
  const double a0 = van_der_waals.cutoff_distance;
  switch (short_range) {
    case ShortRangeModel::kDmtM:
      v.Positive("reduced_modulus", reduced_modulus, "Pa");
      break;
    case ShortRangeModel::kLennardJones:
      v.Positive("lennard_jones_sigma", lennard_jones_sigma, "m");
      break;
    case ShortRangeModel::kNone:
      break;
  }
  if (capillary_enabled) {
    capillary.ValidateOrThrow();
    RequireSame(v, "capillary.tip_radius", capillary.tip_radius, "van_der_waals.tip_radius", R);
    RequireSame(v, "capillary.contact_distance", capillary.contact_distance, "van_der_waals.cutoff_distance", a0);
  }
  if (electrostatic_enabled) {
    electrostatic.ValidateOrThrow();
    if (electrostatic.geometry != ElectrostaticGeometry::kParallelPlates) {
      RequireSame(v, "electrostatic.tip_radius", electrostatic.tip_radius, "van_der_waals.tip_radius", R);
    }
    RequireSame(v, "electrostatic.cutoff_distance", electrostatic.cutoff_distance, "van_der_waals.cutoff_distance",
                a0);
  }
  if (double_layer_enabled) double_layer.ValidateOrThrow();
  if (viscous_enabled) viscous.ValidateOrThrow();
}

TipSampleInteraction::TipSampleInteraction(const TipSampleInteractionParams& params) : params_(params) {
  params_.ValidateOrThrow();
  const VanDerWaalsParams& vdw = params_.van_der_waals;
  const double A = vdw.hamaker_constant;
  const double R = vdw.tip_radius;
  if (params_.capillary_enabled) capillary_.emplace(params_.capillary);
  pull_off_force_ = CalcDmtPullOffForce(A, R, vdw.cutoff_distance);
  hertz_prefactor_ = (4.0 / 3.0) * params_.reduced_modulus * std::sqrt(R);
  const double sigma = params_.lennard_jones_sigma;
  const double s2 = sigma * sigma;
  lj_prefactor_ = A * R * s2 * s2 * s2 / 180.0;
  lj_floor_ = 0.1 * sigma;
  const DoubleLayerParams& dl = params_.double_layer;
  double_layer_prefactor_ = 4.0 * common::kPi * R / (dl.relative_permittivity * common::kVacuumPermittivity) *
                            dl.tip_charge_density * dl.sample_charge_density * dl.debye_length;
  viscous_prefactor_ = params_.viscous.sample_viscosity * std::sqrt(R);
}

}  // namespace nanoteleop::nanophysics
