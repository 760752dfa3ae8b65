#pragma once
/// Text helpers shared by every parser of user input (quantities, scenario values, command-line specs, AFM files).

#include <string_view>
#include <vector>

namespace nanoteleop::common {

/// ASCII whitespace, the default set `Trim` removes.
inline constexpr std::string_view kWhitespace = " \t\n\r\f\v";
/// Whitespace and quotes: command-line specs (`--vary`, `--free`, `--match`) whose parts users may quote.
inline constexpr std::string_view kWhitespaceAndQuotes = " \t\n\r\f\v\"'";

/// `text` without leading and trailing characters from `characters`.
std::string_view Trim(std::string_view text, std::string_view characters = kWhitespace);

/// Splits at every `delimiter`: n delimiters give n + 1 fields, none trimmed ("a,,b," → "a", "", "b", "").
std::vector<std::string_view> SplitFields(std::string_view text, char delimiter);

}  // namespace nanoteleop::common
