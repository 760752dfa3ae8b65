#pragma once
/// A CSV/TSV table of named columns, as written by `nanoteleop run` (log.csv) or by a lab instrument, for the
/// scenario fit (calibration/scenario_fit.h).
///
/// Format: lines starting with '#' and empty lines are skipped; the first other line is the header (column
/// names); the delimiter is ',' unless the header contains a tab (then '\t') or a ';' (then ';'). Fields may be
/// quoted with '"'. Every field is read as a number (strtod, the whole field); a field that is not a number is
/// NaN in `numeric` and kept as text only for the column named `text_column` (e.g. the `segment` column of a
/// force-curve log). Values are stored as written: units are the caller's business.
///
/// Errors: one line `<source>: <what>; <how to fix>` as a common::ValidationError (a ragged row, no header).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/quantity.h"

namespace nanoteleop::calibration {

struct LogTable {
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

/// The dimension a log column's name declares by its unit suffix (_N, _m, _s, _J, _Pa, _V, _Hz, as `nanoteleop run`
/// names them); dimensionless for none of these.
common::Dimension ColumnDimension(std::string_view column);

/// Parses CSV text. Throws common::ValidationError.
LogTable ParseCsvTable(std::string_view text, std::string source, std::string_view text_column);
/// Reads and parses a file; the source is its file name. Throws common::ValidationError (also for an unreadable
/// file).
LogTable ReadCsvTable(const std::string& path, std::string_view text_column);

}  // namespace nanoteleop::calibration
