#include "common/error.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <type_traits>

#include "common/quantity.h"
#include "common/validation.h"

namespace nanoteleop::common {
namespace {

// The CLI's one catch (common::Error) and the rewrapping handlers (common::ValidationError) rely on these.
static_assert(std::is_base_of_v<std::runtime_error, Error>);
static_assert(std::is_base_of_v<Error, ValidationError>);
static_assert(std::is_base_of_v<ValidationError, QuantityError>);
static_assert(std::is_base_of_v<Error, IoError>);
static_assert(!std::is_base_of_v<ValidationError, IoError>);
static_assert(!std::is_base_of_v<std::invalid_argument, Error>);

TEST(ErrorTest, LibraryErrorsReachOneCatchWithTheirMessage) {
  const auto message_of = [](const auto& throwing) -> std::string {
    try {
      throwing();
    } catch (const Error& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_EQ(message_of([] { ThrowValidationError("cantilever", "stiffness", -0.2, "N/m", "> 0"); }),
            "cantilever.stiffness (-0.2 N/m) must be > 0");
  EXPECT_EQ(message_of([] { (void)ParseQuantityAs("20 V", dimensions::kLength, "tip.radius"); }),
            "tip.radius: \"20 V\" is a voltage (V); expected a length (m), e.g. \"20 nm\"");
  EXPECT_EQ(message_of([] { throw IoError("out/log.csv: write failed"); }), "out/log.csv: write failed");
}

}  // namespace
}  // namespace nanoteleop::common
