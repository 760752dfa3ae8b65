#pragma once
/// A small table of tip, sample and medium materials with the properties the force and contact laws need.
///
/// Fields (SI): hamaker_constant A11 (self, across vacuum) J; youngs_modulus E Pa; poisson_ratio ν (1);
/// density ρ kg/m³; surface_energy γ J/m²; water_contact_angle θ rad.
///
/// `surface_energy` is the *dispersive* value consistent with the Hamaker constant, γ = A/(24π·D0²) with
/// D0 = 0.165 nm (docs/models.md §2.1), not a measured total surface energy: it is what makes W = 2γ = A/(12π·D0²)
/// reproduce the DMT-M pull-off AR/(6·D0²) = 2πRW, so vdW adhesion and DMT/JKR contact models agree.
/// (For water this gives 0.018 J/m², not the 0.072 N/m liquid–vapour tension used by the capillary model.)
///
/// Values: docs/models.md §2.1 (Hamaker table, recommended defaults), §2.2 (contact angles), §3 (E, ν, ρ). Entries
/// marked "moderate" carry a literature spread of ±30 % (bulk Si, HOPG, W). `water` has no elastic properties
/// (E = 0, ν = 0.5 as an incompressible liquid) and cannot be used in CalcReducedModulus.
///
/// Combining rules: CalcCombinedHamakerConstant(tip, sample) = √(A_tip·A_sample) (geometric rule, across vacuum or
/// air); CalcReducedModulus: 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 (Hertz/DMT/JKR effective modulus, Pa).
/// Reference: docs/models.md §2.1, §3 (reduced-modulus check table: Si tip on Si 88.8 GPa, on SiO₂ 52.3 GPa, ...).

#include <span>
#include <string_view>
#include <vector>

namespace nanoteleop::nanophysics {

struct Material {
  std::string_view name;          ///< key used in scenario files, e.g. "silicon_nitride"
  double hamaker_constant = 0.0;  ///< A11 across vacuum, J
  double youngs_modulus = 0.0;    ///< E, Pa (0 for liquids)
  double poisson_ratio = 0.0;     ///< ν, dimensionless
  double density = 0.0;           ///< ρ, kg/m³
  double surface_energy = 0.0;    ///< γ = A/(24π·D0²), J/m² (dispersive, see the header comment)
  double water_contact_angle = 0.0;  ///< θ of water on the material, rad
  std::string_view note;          ///< provenance and confidence
};

/// The whole table, in a fixed order (silicon first).
std::span<const Material> Materials();

/// The names of Materials(), in table order.
std::vector<std::string_view> MaterialNames();

/// The material called `name`. Throws common::ValidationError:
/// `unknown material "foo"; known: silicon, silicon_dioxide, ...`.
const Material& FindMaterial(std::string_view name);

/// √(A_tip·A_sample), J: the geometric combining rule for two materials interacting across vacuum/air.
double CalcCombinedHamakerConstant(const Material& tip, const Material& sample);

/// E* with 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2, Pa. Requires E > 0 and −1 < ν ≤ 0.5 for both bodies; throws
/// common::ValidationError ("reduced_modulus.youngs_modulus_1 (0 Pa) must be > 0").
double CalcReducedModulus(double youngs_modulus_1, double poisson_ratio_1, double youngs_modulus_2,
                          double poisson_ratio_2);
double CalcReducedModulus(const Material& tip, const Material& sample);

}  // namespace nanoteleop::nanophysics
