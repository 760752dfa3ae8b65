// The names of the slave model kinds (docs/conventions.md, "Enumerations and their names").

#include "simulation/slave_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"

namespace nanoteleop::simulation {
namespace {

TEST(SlaveModelKindTest, NameAndParseAreInverse) {
  for (const SlaveModelKind kind : {SlaveModelKind::kQuasiStatic, SlaveModelKind::kDynamic}) {
    EXPECT_EQ(ParseSlaveModelKind(SlaveModelKindName(kind)), kind);
  }
  EXPECT_EQ(SlaveModelKindName(SlaveModelKind::kQuasiStatic), "quasi_static");
}

TEST(SlaveModelKindTest, UnknownNameListsTheKinds) {
  EXPECT_THAT([] { ParseSlaveModelKind("quasistatic"); },
              ::testing::ThrowsMessage<common::ValidationError>(
                  ::testing::StrEq("slave.model (\"quasistatic\") must be one of quasi_static, dynamic")));
}

}  // namespace
}  // namespace nanoteleop::simulation
