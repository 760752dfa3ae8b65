#include "common/enum_names.h"

#include <gtest/gtest.h>

#include <array>
#include <string_view>

namespace nanoteleop::common {
namespace {

enum class Fruit { kApple, kPear, kQuince };

constexpr NameTable<Fruit, 3> kFruitNames = {{
    {Fruit::kApple, "apple"},
    {Fruit::kPear, "pear"},
    {Fruit::kQuince, "quince"},
}};

TEST(EnumNamesTest, NameAndParseAreInverse) {
  for (const auto& [fruit, name] : kFruitNames) {
    EXPECT_EQ(NameOf(kFruitNames, fruit), name);
    EXPECT_EQ(ParseName(kFruitNames, "basket.fruit", name), fruit);
    EXPECT_EQ(TryParseName(kFruitNames, name), fruit);
  }
  static_assert(NameOf(kFruitNames, Fruit::kPear) == "pear");
  EXPECT_EQ(TryParseName(kFruitNames, "Apple"), std::nullopt);  // names are case-sensitive
}

TEST(EnumNamesTest, UnknownNameNamesTheFieldTheValueAndTheChoices) {
  try {
    ParseName(kFruitNames, "basket.fruit", "plum");
    ADD_FAILURE() << "no refusal";
  } catch (const ValidationError& error) {
    EXPECT_STREQ(error.what(), "basket.fruit (\"plum\") must be one of apple, pear, quince");
  }
}

TEST(EnumNamesTest, MustBeOneOfFormatsAnyList) {
  constexpr std::array<std::string_view, 2> kAllowed = {"on", "off"};
  EXPECT_EQ(MustBeOneOf("switch", "", kAllowed), "switch (\"\") must be one of on, off");
}

}  // namespace
}  // namespace nanoteleop::common
