#pragma once
/// Text helpers shared by every parser of user input (quantities, scenario values, command-line specs, AFM files).

#include <optional>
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

/// The whole of `text` (trimmed, an optional leading '+') as a double: decimal or exponent notation, "NaN", "inf";
/// out-of-range values as strtod gives them (±inf, a subnormal or 0). nullopt for anything else. Callers throw
/// their error kind naming the key or field, the text and the rule.
std::optional<double> ParseDouble(std::string_view text);

/// The whole of `text` (trimmed, an optional leading '+') as a decimal integer; nullopt for anything else,
/// including values outside `long`.
std::optional<long> ParseInteger(std::string_view text);

}  // namespace nanoteleop::common
