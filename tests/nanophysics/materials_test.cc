#include "nanophysics/materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::nanophysics {
namespace {

constexpr double kDeg = common::kPi / 180.0;

TEST(MaterialsTest, NamesAreUniqueAndFindable) {
  const auto names = MaterialNames();
  EXPECT_EQ(names.size(), 14u);
  EXPECT_EQ(std::set<std::string_view>(names.begin(), names.end()).size(), names.size());
  for (std::string_view name : names) EXPECT_EQ(FindMaterial(name).name, name);
  EXPECT_EQ(FindMaterial("gold").hamaker_constant, 40e-20);
  EXPECT_EQ(FindMaterial("silicon_nitride").youngs_modulus, 250e9);
  EXPECT_EQ(FindMaterial("water").youngs_modulus, 0.0);
}

TEST(MaterialsTest, UnknownNameListsKnownNames) {
  try {
    FindMaterial("foo");
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(),
                 "unknown material \"foo\"; known: silicon, silicon_dioxide, silicon_bare, silicon_nitride, gold, "
                 "mica, graphite, polystyrene, pmma, ptfe, glass, diamond, tungsten, water");
  }
  EXPECT_THROW(FindMaterial("Silicon"), common::ValidationError);  // names are case sensitive
}

TEST(MaterialsTest, ReducedModulusTableOfModelsSection3) {
  // Si tip (169 GPa, ν 0.22) on each sample; printed to 3 significant digits → half a unit of the last digit.
  const Material& tip = FindMaterial("silicon");
  struct Row {
    const char* sample;
    double gpa, half_unit;
  };
  for (const Row& row : {Row{"silicon", 88.8, 0.05}, Row{"silicon_dioxide", 52.3, 0.05},
                         Row{"silicon_nitride", 106, 0.5}, Row{"gold", 62.6, 0.05}, Row{"mica", 47.0, 0.05},
                         Row{"polystyrene", 3.8, 0.05}, Row{"graphite", 31.4, 0.05}}) {
    EXPECT_NEAR(CalcReducedModulus(tip, FindMaterial(row.sample)) / 1e9, row.gpa, row.half_unit) << row.sample;
  }
}

TEST(MaterialsTest, ReducedModulusIsSymmetricAndHalvesForIdenticalBodies) {
  // Identical bodies: E* = E/(2(1 − ν²)); exact up to 2 roundings → 4 ulps.
  const double e_star = CalcReducedModulus(169e9, 0.22, 169e9, 0.22);
  EXPECT_NEAR(e_star, 169e9 / (2.0 * (1.0 - 0.22 * 0.22)), 1e-15 * e_star);
  EXPECT_EQ(CalcReducedModulus(169e9, 0.22, 72e9, 0.17), CalcReducedModulus(72e9, 0.17, 169e9, 0.22));
}

TEST(MaterialsTest, CombinedHamakerReproducesRecommendedPairs) {
  // docs/models.md §2.1, printed to 2 significant digits (±0.05 in the last digit).
  EXPECT_NEAR(CalcCombinedHamakerConstant(FindMaterial("silicon"), FindMaterial("silicon_dioxide")), 6.5e-20,
              0.05e-20);
  EXPECT_NEAR(CalcCombinedHamakerConstant(FindMaterial("silicon_nitride"), FindMaterial("mica")), 1.3e-19,
              0.05e-19);
  EXPECT_NEAR(CalcCombinedHamakerConstant(FindMaterial("silicon"), FindMaterial("gold")), 1.6e-19, 0.05e-19);
  EXPECT_NEAR(CalcCombinedHamakerConstant(FindMaterial("silicon_bare"), FindMaterial("gold")), 2.8e-19, 0.05e-19);
  EXPECT_NEAR(CalcCombinedHamakerConstant(FindMaterial("polystyrene"), FindMaterial("polystyrene")), 6.5e-20,
              0.05e-20);
}

TEST(MaterialsTest, SurfaceEnergyIsTheDispersiveValueOfTheHamakerConstant) {
  // docs/models.md §2.1 table: γ = 0.032 J/m² for A = 6.5e-20, 0.018 for 3.7e-20 (±0.0005).
  EXPECT_NEAR(FindMaterial("silicon").surface_energy, 0.032, 0.0005);
  EXPECT_NEAR(FindMaterial("water").surface_energy, 0.018, 0.0005);
  for (const Material& m : Materials()) {
    const double expected = m.hamaker_constant / (24.0 * common::kPi * 0.165e-9 * 0.165e-9);
    EXPECT_NEAR(m.surface_energy, expected, 1e-15 * expected) << m.name;
  }
}

TEST(MaterialsTest, ContactAnglesLieInTheTypicalRangesOfModelsSection22) {
  struct Range {
    const char* name;
    double low_deg, high_deg;
  };
  for (const Range& r : {Range{"silicon", 0, 30}, Range{"silicon_dioxide", 0, 30}, Range{"glass", 0, 30},
                         Range{"mica", 0, 30}, Range{"silicon_bare", 70, 85}, Range{"gold", 60, 80},
                         Range{"polystyrene", 85, 95}, Range{"pmma", 65, 75}, Range{"ptfe", 108, 115}}) {
    const double theta = FindMaterial(r.name).water_contact_angle;
    EXPECT_GE(theta, r.low_deg * kDeg) << r.name;
    EXPECT_LE(theta, r.high_deg * kDeg) << r.name;
  }
}

TEST(MaterialsTest, EveryEntryIsPhysical) {
  for (const Material& m : Materials()) {
    EXPECT_GT(m.hamaker_constant, 0.0) << m.name;
    EXPECT_GT(m.density, 0.0) << m.name;
    EXPECT_GE(m.youngs_modulus, 0.0) << m.name;
    EXPECT_GT(m.poisson_ratio, -1.0) << m.name;
    EXPECT_LE(m.poisson_ratio, 0.5) << m.name;
    EXPECT_FALSE(m.note.empty()) << m.name;
  }
}

TEST(MaterialsTest, WaterHasNoElasticPropertiesForContact) {
  try {
    CalcReducedModulus(FindMaterial("silicon"), FindMaterial("water"));
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "reduced_modulus.youngs_modulus_2 (0 Pa) must be > 0");
  }
  try {
    CalcReducedModulus(169e9, 0.6, 72e9, 0.17);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "reduced_modulus.poisson_ratio_1 (0.6) must be in (-1, 0.5]");
  }
}

}  // namespace
}  // namespace nanoteleop::nanophysics
