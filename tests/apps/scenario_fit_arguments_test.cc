// The command line's --free/--match/--match-by parsed into the scenario fit's options
// (apps/scenario_fit_arguments.h): every refusal with its message, and the SI factors.
#include "apps/scenario_fit_arguments.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "config/scenario_schema.h"

namespace nanoteleop::apps {
namespace {

using ::testing::HasSubstr;

config::Scenario TruthScenario() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("interaction.van_der_waals.hamaker_constant=6.5e-20 J");
  return scenario;
}

std::string FreeError(const std::string& text) {
  const config::Scenario scenario = TruthScenario();
  try {
    ParseFreeKey(scenario, text);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ScenarioFitArgumentsTest, UnknownKey) {
  EXPECT_THAT(FreeError("tip.radiu=20 nm"), HasSubstr("--free tip.radiu=20 nm: unknown scenario key 'tip.radiu' (did you mean tip.radius?)"));
}

TEST(ScenarioFitArgumentsTest, NonNumericKeys) {
  EXPECT_THAT(FreeError("slave.model=1"), HasSubstr("slave.model is a choice key; only quantity keys"));
  EXPECT_THAT(FreeError("interaction.capillary.enabled=1"), HasSubstr("is a boolean key"));
  EXPECT_THAT(FreeError("logging.every=2"), HasSubstr("is an integer key"));
}

TEST(ScenarioFitArgumentsTest, BadUnitOrDimension) {
  EXPECT_THAT(FreeError("tip.radius=20"), HasSubstr("initial value \"20\" has no unit; expected a length (m)"));
  EXPECT_THAT(FreeError("tip.radius=20 nm:1 nN:50 nm"), HasSubstr("lower bound \"1 nN\" is a force (N); expected a length"));
  EXPECT_THAT(FreeError("tip.radius=20 parsecs"), HasSubstr("initial value"));
  EXPECT_THAT(FreeError("tip.radius=-20 nm"), HasSubstr("must be > 0"));
  try {
    ParseMatch("force_N=F:nm");
    ADD_FAILURE() << "no error";
  } catch (const config::ScenarioError& error) {
    EXPECT_THAT(error.what(), HasSubstr("--match force_N=F:nm: unit \"nm\" is a length (m); expected a force (N)"));
  }
}

TEST(ScenarioFitArgumentsTest, BoundsOrderAndInitialInside) {
  EXPECT_THAT(FreeError("tip.radius=20 nm:30 nm:10 nm"), HasSubstr("lower bound (30 nm) must be < upper bound (10 nm)"));
  EXPECT_THAT(FreeError("tip.radius=20 nm:20 nm:20 nm"), HasSubstr("must be < upper bound"));
  EXPECT_THAT(FreeError("tip.radius=60 nm:10 nm:50 nm"), HasSubstr("initial value (60 nm) must lie within [10 nm, 50 nm]"));
  EXPECT_THAT(FreeError("tip.radius=20 nm:10 nm"), HasSubstr("one value or three"));
}

TEST(ScenarioFitArgumentsTest, ParsedValuesAreSi) {
  const calibration::FreeKey free = ParseFreeKey(TruthScenario(), "tip.radius=25 nm:5 nm:50 nm");
  EXPECT_EQ(free.key, "tip.radius");
  EXPECT_EQ(free.unit, "m");
  EXPECT_DOUBLE_EQ(free.initial, 25e-9);
  EXPECT_DOUBLE_EQ(*free.lower, 5e-9);
  EXPECT_DOUBLE_EQ(*free.upper, 50e-9);
  const calibration::AbscissaSpec by = ParseMatchBy("piezo_position_m=Z:nm");
  EXPECT_EQ(by.simulated_column, "piezo_position_m");
  EXPECT_EQ(by.data_column, "Z");
  EXPECT_DOUBLE_EQ(by.data_factor, 1e-9);
  EXPECT_EQ(ParseMatchBy("time_s").data_column, "time_s");
}

TEST(ScenarioFitArgumentsTest, ParseErrorsOfMatch) {
  EXPECT_THROW(ParseMatch("force_N"), config::ScenarioError);
  EXPECT_THROW(ParseMatch("force_N=F:nN:-1"), config::ScenarioError);
  EXPECT_THROW(ParseMatchBy("=Z"), config::ScenarioError);
  const calibration::MatchSpec match = ParseMatch("force_N=F:nN:50 pN");
  EXPECT_DOUBLE_EQ(match.data_factor, 1e-9);
  EXPECT_DOUBLE_EQ(*match.sigma, 50e-12);
}

}  // namespace
}  // namespace nanoteleop::apps
