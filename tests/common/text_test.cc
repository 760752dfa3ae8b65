#include "common/text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace nanoteleop::common
