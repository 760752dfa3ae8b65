#pragma once
/// Internal helpers shared by the AFM readers (reader_*.cc): text scanning, number parsing, Java .properties,
/// JSON objects, file loading. Not part of the public API of nanoteleop::identification.

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/text.h"
#include "identification/afm_curve.h"
#include "identification/readers.h"

namespace nanoteleop::identification::reader_detail {

/// A whole file's bytes in an uninitialised heap buffer (a std::string would zero it first).
class FileBytes {
 public:
  explicit FileBytes(std::size_t size) : data_(new char[size]), size_(size) {}
  char* data() { return data_.get(); }
  std::size_t size() const { return size_; }
  std::string_view view() const { return {data_.get(), size_}; }

 private:
  std::unique_ptr<char[]> data_;
  std::size_t size_;
};

/// Whole file as bytes. Throws AfmDataError("<name>: cannot open the file (<reason>)").
FileBytes ReadFileBytes(const std::string& path);

std::string ToLower(std::string_view text);
bool StartsWith(std::string_view text, std::string_view prefix);
bool EndsWith(std::string_view text, std::string_view suffix);

/// Splits at '\n' (a trailing '\r' is removed from every line).
std::vector<std::string_view> SplitLines(std::string_view text);

/// A Java .properties file: key → value (escapes \: \= \\ \t \n \uXXXX resolved, continuation lines joined,
/// '#' / '!' comments skipped).
using Properties = std::map<std::string, std::string, std::less<>>;
Properties ParseProperties(std::string_view text);

/// The value of `key`, or nullptr.
const std::string* FindProperty(const Properties& properties, std::string_view key);

/// A JSON object (nlohmann::json): key → value text, strings unescaped, any other value (number, true, false,
/// null, a nested array or object) as compact JSON (a number keeps its value exactly). Throws
/// common::ValidationError for malformed JSON (`parse error at line 2, column 5: ...`) or a value that is not an
/// object.
std::map<std::string, std::string, std::less<>> ParseFlatJsonObject(std::string_view json);

/// Throws AfmDataError `<source>: <what>; give <option>`, the option (kSpringConstantOption, …) as an
/// OptionMessage field.
[[noreturn]] void ThrowGiveOption(std::string_view source, std::string_view what, std::string_view option);

/// Gives a curve without ids its session id (the file name) and curve id ("<session id>:<index>"), runs
/// AfmCurve::ValidateOrThrow(2) and returns the curve.
AfmCurve FinishCurve(AfmCurve curve);

/// "%.17g"-style shortest formatting for messages.
std::string FormatNumber(double value);

}  // namespace nanoteleop::identification::reader_detail
