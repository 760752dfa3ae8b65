#include "nanophysics/electrostatic.h"

#include <cstdio>

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::nanophysics {
namespace {

constexpr common::NameTable<ElectrostaticGeometry, 4> kGeometryNames = {{
    {ElectrostaticGeometry::kSpherePlane, "sphere_plane"},
    {ElectrostaticGeometry::kSpherePlaneHudlet, "sphere_plane_hudlet"},
    {ElectrostaticGeometry::kParallelPlates, "parallel_plates"},
    {ElectrostaticGeometry::kSpherePlaneExact, "sphere_plane_exact"},
}};

}  // namespace

std::string_view ToString(ElectrostaticGeometry geometry) { return common::NameOf(kGeometryNames, geometry); }

ElectrostaticGeometry ParseElectrostaticGeometry(std::string_view name) {
  return common::ParseName(kGeometryNames, "electrostatic.geometry", name);
}

void ElectrostaticParams::ValidateOrThrow() const {
  const common::Validator v("electrostatic");
  v.Finite("bias_voltage", bias_voltage, "V");
  v.Finite("contact_potential", contact_potential, "V");
  v.Finite("relative_permittivity", relative_permittivity, "")
      .Require(relative_permittivity >= 1.0, "relative_permittivity", relative_permittivity, "", ">= 1");
  if (geometry == ElectrostaticGeometry::kParallelPlates) {
    v.Positive("plate_area", plate_area, "m^2");
  } else {
    v.Positive("tip_radius", tip_radius, "m");
  }
  v.Positive("cutoff_distance", cutoff_distance, "m");
  if (geometry == ElectrostaticGeometry::kSpherePlaneExact) {
    v.Require(cutoff_distance >= kMinExactGapPerRadius * tip_radius, "cutoff_distance", cutoff_distance, "m",
              ">= 1e-7·tip_radius (" + common::FormatQuantity(kMinExactGapPerRadius * tip_radius, "m") +
                  ") for the sphere_plane_exact series to converge");
  }
}

std::optional<std::string> CalcProximityElectrostaticWarning(const ElectrostaticParams& params, double max_gap) {
  if (params.geometry != ElectrostaticGeometry::kSpherePlane) return std::nullopt;
  const double limit = kProximityValidGapPerRadius * params.tip_radius;
  if (!(max_gap > limit)) return std::nullopt;
  const double r = params.tip_radius;
  const double exact = CalcSpherePlaneExactElectrostatic(1.0, r, 1.0, max_gap).force;
  const double proximity = CalcSpherePlaneElectrostatic(1.0, r, 1.0, max_gap).force;
  char excess[32];
  std::snprintf(excess, sizeof excess, "%.0f %%", 100.0 * (proximity / exact - 1.0));
  return "the electrostatic model sphere_plane (−πε0εr·R·V²/d, valid for d ≪ R) is evaluated up to a gap of " +
         common::FormatQuantity(max_gap, "m") + ", beyond R/5 = " + common::FormatQuantity(limit, "m") +
         " for R = " + common::FormatQuantity(r, "m") + ", where it overestimates the force by " + excess +
         "; use interaction.electrostatic.model = sphere_plane_exact (or sphere_plane_hudlet)";
}

}  // namespace nanoteleop::nanophysics
