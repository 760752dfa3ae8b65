#pragma once
/// A CSV/TSV table of named columns: a log written by `nanoteleop run` (log.csv), a lab instrument's export, a
/// piezo or noise series. The one table reader of the libraries (the scenario fit, the series models of
/// `nanoteleop identify`).
///
/// Format: lines starting with '#' and empty lines are skipped; the first other line is the header (column
/// names); the delimiter is ',' unless the header contains a tab (then '\t') or a ';' (then ';'). Fields may be
/// quoted with '"' and are trimmed of whitespace. Every field is read as a number (common::ParseDouble, the
/// whole field); a field that is not a number is NaN in `numeric` and kept as text only for the column named
/// `text_column` (e.g. the `segment` column of a force-curve log). Values are stored as written: units are the
/// caller's business.
///
/// Errors, one line `<source>: <what>; <how to fix>`: common::ValidationError for the content (a ragged row, no
/// header), common::IoError for a file that cannot be opened.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nanoteleop::common {

struct CsvTable {
  std::string source;                          ///< file name (or a label) for messages
  std::vector<std::string> columns;            ///< header names in file order
  std::vector<std::vector<double>> numeric;    ///< numeric[column][row]; NaN where the field is not a number
  std::vector<std::string> text;               ///< the `text_column`'s fields (empty when it is absent)

  std::size_t rows() const { return numeric.empty() ? 0 : numeric.front().size(); }
  /// Index of `column` by name, or by 1-based position written "#3"; nullopt when absent.
  std::optional<std::size_t> Find(std::string_view column) const;
  /// "a, b, c" for messages.
  std::string ColumnList() const;
};

/// One CSV/TSV line split at `delimiter`: double quotes group a field (and are dropped), '\r' is dropped, and
/// every field is trimmed of whitespace.
std::vector<std::string> SplitCsvRow(std::string_view line, char delimiter);

/// Parses CSV text; `source` names it in messages. Throws common::ValidationError.
CsvTable ParseCsvTable(std::string_view text, std::string source, std::string_view text_column = {});
/// Reads and parses a file; the source is its file name. Throws common::IoError for a file that cannot be opened,
/// common::ValidationError for its content.
CsvTable ReadCsvTable(const std::string& path, std::string_view text_column = {});

}  // namespace nanoteleop::common
