#include "common/text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace nanoteleop::common {
namespace {

using ::testing::ElementsAre;

TEST(TextTest, TrimRemovesWhitespaceAtBothEndsOnly) {
  EXPECT_EQ(Trim("  20 nm\t\r\n"), "20 nm");
  EXPECT_EQ(Trim("\f\va b\v"), "a b");
  EXPECT_EQ(Trim("x"), "x");
  EXPECT_EQ(Trim(" \t\r\n"), "");
  EXPECT_EQ(Trim(""), "");
}

TEST(TextTest, TrimWithQuotesUnquotesSpecParts) {
  EXPECT_EQ(Trim(" \"10 nm\" ", kWhitespaceAndQuotes), "10 nm");
  EXPECT_EQ(Trim("'log'", kWhitespaceAndQuotes), "log");
  EXPECT_EQ(Trim("\"a\"b\"", kWhitespaceAndQuotes), "a\"b");
  EXPECT_EQ(Trim("\"\"", kWhitespaceAndQuotes), "");
}

TEST(TextTest, SplitFieldsKeepsEmptyAndUntrimmedFields) {
  EXPECT_THAT(SplitFields("a,,b,", ','), ElementsAre("a", "", "b", ""));
  EXPECT_THAT(SplitFields(" x : y ", ':'), ElementsAre(" x ", " y "));
  EXPECT_THAT(SplitFields("", ','), ElementsAre(""));
  EXPECT_THAT(SplitFields("abc", ';'), ElementsAre("abc"));
}

TEST(TextTest, ParseDoubleTakesOnlyAWholeNumber) {
  EXPECT_EQ(ParseDouble(" 2.5e-9 "), 2.5e-9);
  EXPECT_EQ(ParseDouble("+4"), 4.0);
  EXPECT_EQ(ParseDouble("-inf"), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(*ParseDouble("NaN")));
  EXPECT_EQ(ParseDouble("1e999"), std::numeric_limits<double>::infinity());  // strtod's overflow value
  EXPECT_FALSE(ParseDouble("2.5 nm").has_value());
  EXPECT_FALSE(ParseDouble("").has_value());
  EXPECT_FALSE(ParseDouble("+").has_value());
}

TEST(TextTest, ParseIntegerTakesOnlyAWholeIntegerInRange) {
  EXPECT_EQ(ParseInteger("42"), 42L);
  EXPECT_EQ(ParseInteger(" +7\t"), 7L);
  EXPECT_EQ(ParseInteger("-3"), -3L);
  EXPECT_FALSE(ParseInteger("1.5").has_value());
  EXPECT_FALSE(ParseInteger("3x").has_value());
  EXPECT_FALSE(ParseInteger("99999999999999999999").has_value());
  EXPECT_FALSE(ParseInteger("").has_value());
}

}  // namespace
}  // namespace nanoteleop::common
