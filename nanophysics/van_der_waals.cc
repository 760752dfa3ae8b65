#include "nanophysics/van_der_waals.h"

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::nanophysics {
namespace {

constexpr common::NameTable<VanDerWaalsGeometry, 5> kGeometryNames = {{
    {VanDerWaalsGeometry::kSpherePlane, "sphere_plane"},
    {VanDerWaalsGeometry::kSpherePlaneExact, "sphere_plane_exact"},
    {VanDerWaalsGeometry::kSphereSphere, "sphere_sphere"},
    {VanDerWaalsGeometry::kCylinderPlane, "cylinder_plane"},
    {VanDerWaalsGeometry::kConePlane, "cone_plane"},
}};

}  // namespace

std::string_view ToString(VanDerWaalsGeometry geometry) { return common::NameOf(kGeometryNames, geometry); }

VanDerWaalsGeometry ParseVanDerWaalsGeometry(std::string_view name) {
  return common::ParseName(kGeometryNames, "van_der_waals.geometry", name);
}

void VanDerWaalsParams::ValidateOrThrow() const {
  const common::Validator v("van_der_waals");
  v.Finite("hamaker_constant", hamaker_constant, "J");
  v.Positive("tip_radius", tip_radius, "m");
  v.Positive("cutoff_distance", cutoff_distance, "m");
  switch (geometry) {
    case VanDerWaalsGeometry::kSphereSphere:
      v.Positive("second_radius", second_radius, "m");
      break;
    case VanDerWaalsGeometry::kCylinderPlane:
      v.Positive("cylinder_length", cylinder_length, "m");
      break;
    case VanDerWaalsGeometry::kConePlane:
      v.InOpenRange("cone_half_angle", cone_half_angle, "rad", 0.0, common::kPi / 2.0);
      break;
    case VanDerWaalsGeometry::kSpherePlane:
    case VanDerWaalsGeometry::kSpherePlaneExact:
      break;
  }
  if (retarded) {
    v.Require(geometry == VanDerWaalsGeometry::kSpherePlane || geometry == VanDerWaalsGeometry::kSphereSphere,
              "retarded", 1.0, "",
              "false for geometry " + std::string(ToString(geometry)) +
                  " (Gregory's retardation is for sphere_plane and sphere_sphere)");
    v.Positive("retardation_wavelength", retardation_wavelength, "m");
  }
}

}  // namespace nanoteleop::nanophysics
