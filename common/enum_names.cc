#include "common/enum_names.h"

namespace nanoteleop::common {

std::string MustBeOneOf(std::string_view what, std::string_view value, std::span<const std::string_view> allowed) {
  std::string message = std::string(what) + " (\"" + std::string(value) + "\") must be one of ";
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i > 0) message += ", ";
    message += allowed[i];
  }
  return message;
}

}  // namespace nanoteleop::common
