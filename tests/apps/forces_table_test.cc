// The `nanoteleop forces` table against the acceptance numbers and docs/models.md, recomputed from formulas.
#include "apps/forces_table.h"
#include "assembly/interaction_setup.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>

#include "common/error.h"
#include "common/physical_constants.h"
#include "config/scenario_schema.h"
#include "contact/jkr.h"

namespace nanoteleop::apps {
namespace {

using assembly::BuildInteractionSetup;
using assembly::InteractionSetup;

using ::testing::HasSubstr;
using common::kPi;

config::Scenario MakeScenario(std::initializer_list<const char*> sets) {
  config::Scenario scenario(config::ScenarioSchema());
  for (const char* set : sets) scenario.ApplySet(set);
  return scenario;
}

ForceRow RowAt(std::initializer_list<const char*> sets, double gap) {
  const config::Scenario scenario = MakeScenario(sets);
  const contact::TipSampleContact model(BuildInteractionSetup(scenario).params);
  return EvaluateForceRow(model, gap);
}

// The printed acceptance values have three significant digits: half a unit of the last digit.
constexpr double kHalfDigit3 = 0.5e-3;

TEST(ForcesTableTest, VanDerWaalsAcceptanceValues) {
  const double A = 6.5e-20, R = 20e-9, D = 1e-9;
  const ForceRow derjaguin = RowAt({"tip.radius=20 nm", "interaction.van_der_waals.hamaker_constant=6.5e-20 J",
                                    "interaction.capillary.enabled=false"},
                                   D);
  EXPECT_NEAR(derjaguin.van_der_waals, -A * R / (6 * D * D), 1e-24);  // closed form, round-off only
  EXPECT_NEAR(derjaguin.van_der_waals / -0.217e-9, 1.0, kHalfDigit3 / 0.217);
  EXPECT_EQ(derjaguin.total_approach, derjaguin.van_der_waals);
  EXPECT_EQ(derjaguin.total_retract, derjaguin.van_der_waals);

  const ForceRow exact = RowAt({"interaction.van_der_waals.hamaker_constant=6.5e-20 J",
                                "interaction.capillary.enabled=false",
                                "interaction.van_der_waals.model=sphere_plane_exact"},
                               D);
  EXPECT_NEAR(exact.van_der_waals, -2 * A * R * R * R / (3 * D * D * (D + 2 * R) * (D + 2 * R)), 1e-24);
  EXPECT_NEAR(exact.van_der_waals / -0.206e-9, 1.0, kHalfDigit3 / 0.206);
}

TEST(ForcesTableTest, CapillaryRetractAtContactAddsMeniscusForce) {
  const double R = 20e-9, gamma = 0.072, theta = 20 * kPi / 180;
  const double meniscus = 4 * kPi * R * gamma * std::cos(theta);  // V4: 17.0 nN
  for (double gap : {0.0, 0.1e-9, 0.165e-9}) {
    const ForceRow row = RowAt({"interaction.capillary.contact_angle=20 deg",
                                "interaction.capillary.surface_tension=0.072 N/m"},
                               gap);
    EXPECT_NEAR(row.capillary_retract, -meniscus, 1e-6 * meniscus) << gap;
    EXPECT_NEAR(row.capillary_retract / -17.0e-9, 1.0, 0.05 / 17.0);
  }
}

TEST(ForcesTableTest, CapillaryBranchesDifferBetweenFormationAndRupture) {
  // Defaults: 25 °C, 40 % RH, 20° on both surfaces. r_K = γV_m/(R_g T |ln RH|); the neck forms below
  // r_K(cosθ1 + cosθ2) and ruptures at max(13.8·a0, formation gap).
  const double r_k = 0.072 * 18e-6 / (common::kGasConstant * 298.15 * std::abs(std::log(0.4)));
  const double formation = 2 * r_k * std::cos(20 * kPi / 180);
  const double rupture = 13.8 * 0.165e-9;
  ASSERT_LT(formation, rupture);
  const double between = 0.5 * (formation + rupture);
  const ForceRow middle = RowAt({}, between);
  EXPECT_EQ(middle.capillary_approach, 0.0);
  EXPECT_LT(middle.capillary_retract, 0.0);
  EXPECT_EQ(RowAt({}, rupture * 1.01).capillary_retract, 0.0);
  const ForceRow below = RowAt({}, formation * 0.99);
  EXPECT_LT(below.capillary_approach, 0.0);
  EXPECT_EQ(below.capillary_approach, below.capillary_retract);
  // Linear law between contact and rupture.
  const double meniscus = 4 * kPi * 20e-9 * 0.072 * std::cos(20 * kPi / 180);
  EXPECT_NEAR(middle.capillary_retract, -meniscus * (rupture - between) / (rupture - 0.165e-9), 1e-6 * meniscus);
}

TEST(ForcesTableTest, ElectrostaticAcceptanceValue) {
  const ForceRow row = RowAt({"interaction.capillary.enabled=false", "interaction.electrostatic.enabled=true",
                              "interaction.electrostatic.bias=1 V"},
                             1e-9);
  const double expected = -kPi * common::kVacuumPermittivity * 20e-9 * 1.0 / 1e-9;  // V20, d ≪ R form
  EXPECT_NEAR(row.electrostatic, expected, 1e-12 * std::abs(expected));
  EXPECT_NEAR(row.electrostatic / -0.556e-9, 1.0, kHalfDigit3 / 0.556);
  // The contact potential difference subtracts from the bias: 1 V bias against 1 V CPD gives no force.
  EXPECT_EQ(RowAt({"interaction.electrostatic.enabled=true", "interaction.electrostatic.bias=1 V",
                   "interaction.electrostatic.contact_potential=1 V"},
                  1e-9)
                .electrostatic,
            0.0);
}

TEST(ForcesTableTest, ColumnsSumToTotals) {
  for (double gap : {-0.2e-9, 0.0, 0.1e-9, 0.5e-9, 1e-9, 2e-9, 5e-9}) {
    const ForceRow r = RowAt({"interaction.electrostatic.enabled=true", "interaction.electrostatic.bias=2 V"}, gap);
    EXPECT_DOUBLE_EQ(r.total_approach, r.van_der_waals + r.capillary_approach + r.electrostatic + r.contact);
    EXPECT_DOUBLE_EQ(r.total_retract, r.van_der_waals + r.capillary_retract + r.electrostatic + r.contact);
  }
}

TEST(ForcesTableTest, DmtWithConsistentAdhesionEqualsDmtM) {
  // With W = A/(12π a0²), DMT's 2πRW equals the saturated vdW AR/(6a0²): the contact column is pure Hertz.
  const double A = 6.5e-20, R = 20e-9, a0 = 0.165e-9, gap = 0.05e-9;
  const double e_star = contact::CalcReducedModulus(169e9, 0.22, 72e9, 0.17);
  const double hertz = 4.0 / 3.0 * e_star * std::sqrt(R) * std::pow(a0 - gap, 1.5);
  const ForceRow dmt = RowAt({"interaction.capillary.enabled=false"}, gap);
  const ForceRow hertz_row = RowAt({"interaction.capillary.enabled=false", "interaction.contact.model=hertz"}, gap);
  EXPECT_NEAR(dmt.contact, hertz, 1e-9 * hertz);
  EXPECT_NEAR(hertz_row.contact, hertz, 1e-12 * hertz);
  EXPECT_NEAR(dmt.total_approach, -A * R / (6 * a0 * a0) + hertz, 1e-9 * hertz);
  // An explicit W changes the DMT adhesion but not the Hertz (DMT-M) one.
  const ForceRow dmt_w = RowAt({"interaction.capillary.enabled=false", "interaction.contact.work_of_adhesion=0.1 J/m^2"}, gap);
  EXPECT_NEAR(dmt_w.total_approach, hertz - 2 * kPi * R * 0.1, 1e-9 * hertz);
}

TEST(ForcesTableTest, JkrTotalInContactIsTheJkrLaw) {
  const double R = 20e-9, a0 = 0.165e-9, gap = 0.0;
  const double e_star = contact::CalcReducedModulus(169e9, 0.22, 72e9, 0.17);
  const double W = 6.5e-20 / (12 * kPi * a0 * a0);
  const ForceRow row = RowAt({"interaction.capillary.enabled=false", "interaction.contact.model=jkr"}, gap);
  // Contact forms where −AR/(6d_f²) equals JKR's −(4/3)πRW at δ = 0: d_f = √(A/(8πW)) = √1.5·a0 for this W.
  const double formation_gap = std::sqrt(6.5e-20 / (8 * kPi * W));
  const double expected = contact::CalcJkrContact<double>(e_star, R, W, formation_gap - gap).force;
  // 1e-9: d_f is bisected to rounding; the rest is the same closed form.
  EXPECT_NEAR(row.total_approach, expected, 1e-9 * std::abs(expected));
  // Out of contact the contact law contributes nothing.
  EXPECT_EQ(RowAt({"interaction.contact.model=jkr"}, 1e-9).contact, 0.0);
}

TEST(ForcesTableTest, ParticleOnSampleUsesEffectiveRadius) {
  const ForceRow row = RowAt({"interaction.capillary.enabled=false", "interaction.van_der_waals.model=sphere_sphere",
                              "sample.radius=20 nm"},
                             1e-9);
  EXPECT_NEAR(row.van_der_waals, -6.5e-20 * 10e-9 / (6 * 1e-18), 1e-24);  // R1R2/(R1+R2) = 10 nm
}

std::string SetupError(std::initializer_list<const char*> sets) {
  try {
    const config::Scenario scenario = MakeScenario(sets);
    BuildInteractionSetup(scenario);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "<no error>";
}

TEST(ForcesTableTest, InconsistentCombinationsNameTheKey) {
  EXPECT_EQ(SetupError({"interaction.van_der_waals.model=sphere_sphere"}),
            "default: sample.radius: auto: must be set when interaction.van_der_waals.model is sphere_sphere");
  EXPECT_THAT(SetupError({"tip.material=unobtainium"}),
              HasSubstr("--set: tip.material: unobtainium: unknown material; known: silicon,"));
  EXPECT_THAT(SetupError({"sample.material=water"}),
              HasSubstr("sample.youngs_modulus: auto: material water has no elastic modulus"));
  EXPECT_EQ(SetupError({"sample.material=water", "sample.youngs_modulus=1 GPa", "sample.poisson_ratio=0.45"}),
            "<no error>");
  EXPECT_THAT(SetupError({"interaction.van_der_waals.retarded=true", "interaction.van_der_waals.model=cone_plane"}),
              HasSubstr("retardation applies to sphere_plane and sphere_sphere only"));
}

TEST(ForcesTableTest, GapListsAndRanges) {
  const auto gaps = ParseGapList("0.5 nm,1 nm, 2 nm", "--gaps");
  ASSERT_EQ(gaps.size(), 3u);
  EXPECT_DOUBLE_EQ(gaps[2], 2e-9);
  EXPECT_THROW(ParseGapList("0.5 nm,1", "--gaps"), common::ValidationError);
  EXPECT_THROW(ParseGapList("0.5 nm,,1 nm", "--gaps"), common::ValidationError);
  const auto range = MakeGapRange(0.0, 5e-9, 51);
  ASSERT_EQ(range.size(), 51u);
  EXPECT_DOUBLE_EQ(range[10], 1e-9);
  EXPECT_DOUBLE_EQ(range.back(), 5e-9);
  EXPECT_THROW(MakeGapRange(1e-9, 0.0, 5), common::ValidationError);
  EXPECT_THROW(MakeGapRange(0.0, 1e-9, 0), common::ValidationError);
}

TEST(ForcesTableTest, CsvHeaderIsTheContract) {
  std::ostringstream out;
  WriteForcesCsv(out, {ForceRow{1e-9, -2e-10, 0, 0, 0, 0, -2e-10, -2e-10}});
  EXPECT_EQ(out.str(),
            "gap_m,van_der_waals_N,capillary_approach_N,capillary_retract_N,electrostatic_N,contact_N,"
            "total_approach_N,total_retract_N\n1e-09,-2e-10,0,0,0,0,-2e-10,-2e-10\n");
}

}  // namespace
}  // namespace nanoteleop::apps
