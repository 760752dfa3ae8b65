#include "common/unit_suffix.h"

#include <gtest/gtest.h>

#include "common/quantity.h"

namespace nanoteleop::common {
namespace {

// The examples of docs/conventions.md, "Unit suffixes in names".
TEST(UnitSuffixTest, SpellsTheConventionsExamples) {
  EXPECT_EQ(UnitSuffix("m"), "_m");
  EXPECT_EQ(UnitSuffix("Pa"), "_Pa");
  EXPECT_EQ(UnitSuffix("N/m"), "_N_per_m");
  EXPECT_EQ(UnitSuffix("m/V"), "_m_per_V");
  EXPECT_EQ(UnitSuffix("m^2/Hz"), "_m2_per_Hz");
  EXPECT_EQ(UnitSuffix("1/V"), "_per_V");
  EXPECT_EQ(UnitSuffix("m^2"), "_m2");
  EXPECT_EQ(UnitSuffix("J/m^2"), "_J_per_m2");
  EXPECT_EQ(UnitSuffix("m^3/mol"), "_m3_per_mol");
  EXPECT_EQ(UnitSuffix("N*s/m"), "_N_s_per_m");
}

TEST(UnitSuffixTest, ReadsEverySpellingOfProductsAndPowers) {
  EXPECT_EQ(UnitSuffix("N\xC2\xB7s/m"), "_N_s_per_m");  // N·s/m
  EXPECT_EQ(UnitSuffix("N s/m"), "_N_s_per_m");
  EXPECT_EQ(UnitSuffix("J/m\xC2\xB2"), "_J_per_m2");   // J/m²
  EXPECT_EQ(UnitSuffix("m\xC2\xB3/mol"), "_m3_per_mol");  // m³/mol
  EXPECT_EQ(UnitSuffix("Pa*s"), "_Pa_s");
  EXPECT_EQ(UnitSuffix("kg*m^-3"), "_kg_per_m3");
  EXPECT_EQ(UnitSuffix("s^-1"), "_per_s");
  EXPECT_EQ(UnitSuffix(" Hz "), "_Hz");
}

TEST(UnitSuffixTest, DimensionlessHasNone) {
  EXPECT_EQ(UnitSuffix(""), "");
  EXPECT_EQ(UnitSuffix("1"), "");
}

TEST(UnitSuffixTest, SpellsTheSiSymbolOfEveryNamedDimension) {
  namespace d = dimensions;
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kDamping)), "_N_s_per_m");
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kDensity)), "_kg_per_m3");
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kViscosity)), "_Pa_s");
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kArea)), "_m2");
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kSurfaceChargeDensity)), "_C_per_m2");
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kVoltage.Inverse())), "_per_V");
  EXPECT_EQ(UnitSuffix(SiUnitSymbol(d::kLength * d::kTime.Pow(-2))), "_m_per_s2");  // "m*s^-2"
}

}  // namespace
}  // namespace nanoteleop::common
