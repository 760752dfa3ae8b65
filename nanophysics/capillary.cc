#include "nanophysics/capillary.h"

#include <string>

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::nanophysics {
namespace {

constexpr common::NameTable<CapillaryDistanceLaw, 2> kLawNames = {{
    {CapillaryDistanceLaw::kLinear, "linear"},
    {CapillaryDistanceLaw::kCircularMeniscus, "circular_meniscus"},
}};

/// pyDAMPF's capillary range D_c = 13.8·a0 (2.277 nm for a0 = 0.165 nm).
constexpr double kPyDampfRuptureFactor = 13.8;

double SumOfCosines(const CapillaryParams& p) {
  return std::cos(p.tip_contact_angle) + std::cos(p.sample_contact_angle);
}

bool CanFormNeck(const CapillaryParams& p) { return p.relative_humidity > 0.0 && SumOfCosines(p) > 0.0; }

}  // namespace

std::string_view ToString(CapillaryDistanceLaw law) { return common::NameOf(kLawNames, law); }

CapillaryDistanceLaw ParseCapillaryDistanceLaw(std::string_view name) {
  return common::ParseName(kLawNames, "capillary.distance_law", name);
}

double CalcKelvinRadius(double surface_tension, double molar_volume, double temperature, double relative_humidity) {
  if (relative_humidity <= 0.0) return 0.0;
  return surface_tension * molar_volume /
         (common::kGasConstant * temperature * std::abs(std::log(relative_humidity)));
}

double CalcKelvinRadius(const CapillaryParams& p) {
  return CalcKelvinRadius(p.surface_tension, p.molar_volume, p.temperature, p.relative_humidity);
}

double CalcMeniscusContactForce(double tip_radius, double surface_tension, double tip_contact_angle,
                                double sample_contact_angle) {
  return 2.0 * common::kPi * tip_radius * surface_tension *
         (std::cos(tip_contact_angle) + std::cos(sample_contact_angle));
}

double CalcCapillaryContactForce(const CapillaryParams& p) {
  const double smooth =
      CalcMeniscusContactForce(p.tip_radius, p.surface_tension, p.tip_contact_angle, p.sample_contact_angle);
  if (!p.has_asperity() || !CanFormNeck(p)) return smooth;
  // Wetted area at contact: the asperity alone (2πr·h_m) or the sphere beyond it (2πR·(h_m − h)), the larger.
  const double sum_cos = SumOfCosines(p);
  const double asperity_only = p.asperity_radius * sum_cos;
  const double sphere_wetted = p.tip_radius * (sum_cos - p.asperity_height / CalcKelvinRadius(p));
  return 2.0 * common::kPi * p.surface_tension * (asperity_only > sphere_wetted ? asperity_only : sphere_wetted);
}

double CalcNeckFormationGap(const CapillaryParams& p) {
  if (!CanFormNeck(p)) return 0.0;
  return CalcKelvinRadius(p) * SumOfCosines(p);
}

double CalcRuptureDistance(const CapillaryParams& p) {
  if (p.rupture_distance > 0.0) return p.rupture_distance;
  const double a0 = p.contact_distance;
  switch (p.distance_law) {
    case CapillaryDistanceLaw::kCircularMeniscus:
      return CanFormNeck(p) ? a0 + CalcKelvinRadius(p) * SumOfCosines(p) : a0;
    case CapillaryDistanceLaw::kLinear:
      break;
  }
  const double pydampf = kPyDampfRuptureFactor * a0;
  const double formation = CalcNeckFormationGap(p);
  return formation > pydampf ? formation : pydampf;
}

void CapillaryParams::ValidateOrThrow() const {
  const common::Validator v("capillary");
  v.Positive("surface_tension", surface_tension, "N/m");
  v.InClosedRange("tip_contact_angle", tip_contact_angle, "rad", 0.0, common::kPi);
  v.InClosedRange("sample_contact_angle", sample_contact_angle, "rad", 0.0, common::kPi);
  v.Positive("molar_volume", molar_volume, "m^3/mol");
  v.Positive("temperature", temperature, "K");
  v.InHalfOpenRange("relative_humidity", relative_humidity, "", 0.0, 1.0);
  v.Positive("tip_radius", tip_radius, "m");
  v.Positive("contact_distance", contact_distance, "m");
  v.NonNegative("asperity_radius", asperity_radius, "m");
  v.NonNegative("asperity_height", asperity_height, "m");
  if (has_asperity()) {
    v.Require(asperity_radius < tip_radius, "asperity_radius", asperity_radius, "m",
              "< tip_radius (" + common::FormatQuantity(tip_radius, "m") + ")");
  } else {
    v.Require(asperity_height == 0.0, "asperity_height", asperity_height, "m",
              "0 without an asperity (asperity_radius = 0 m)");
  }
  v.Finite("rupture_distance", rupture_distance, "m");
  if (rupture_distance > 0.0) {
    const double formation = CalcNeckFormationGap(*this);
    v.Require(rupture_distance >= formation, "rupture_distance", rupture_distance, "m",
              ">= the neck formation gap r_K(cos(theta1) + cos(theta2)) (" + common::FormatQuantity(formation, "m") +
                  ")");
    v.GreaterThan("rupture_distance", rupture_distance, "m", contact_distance,
                  "contact_distance (" + common::FormatQuantity(contact_distance, "m") + ")");
  }
}

CapillaryModel::CapillaryModel(const CapillaryParams& params) : params_(params) {
  params_.ValidateOrThrow();
  kelvin_radius_ = CalcKelvinRadius(params_);
  can_form_neck_ = CanFormNeck(params_);
  formation_gap_ = CalcNeckFormationGap(params_);
  rupture_distance_ = CalcRuptureDistance(params_);
  const double f0 = CalcCapillaryContactForce(params_);
  contact_force_ = f0 > 0.0 ? f0 : 0.0;
}

}  // namespace nanoteleop::nanophysics
