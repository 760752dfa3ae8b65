#pragma once
/// The run log of an experiment (docs/run.md "log.csv"): typed columns with their units, the values in memory
/// exactly as the experiment computed them, and the one formatter that writes them as text. log.csv is this
/// formatter's output (runner/log_writer.h), `replay` compares a logged file with it, and calibration/ reads the
/// exact doubles, so a file and the memory of the same run cannot disagree.
///
/// Column kinds and their text (one field, no quoting; the C locale's printf):
///   kInteger       "%lld" of the value (stored as a double: exact for |n| ≤ 2^53, counts, 0/1 flags, `sequence`)
///   kReal          "%.12g" (12 significant digits: the logged channels)
///   kExactReal     "%.17g" (round-trips the double: the operator drive force that `replay` feeds back)
///   kText          the text as appended (a categorical label such as `segment`: each distinct value is stored
///                  once, rows hold its index)
///   kOptionalReal  "%.12g" of a present value, an empty field for an absent one
/// The header line is the column names joined by ','; rows are the fields joined by ',' with a final '\n'.
///
/// Storage is column-wise. Appending a row writes one value per column into vectors reserved from the expected
/// row count (Reserve), so a row allocates nothing beyond amortised vector growth (a new text value allocates
/// once, the first time it appears). DropStoredRows frees nothing but forgets the stored rows (the log writer's
/// memory-bounded mode, RunOptions::keep_log_rows = false): rows() still counts them, first_stored_row() says
/// where the memory begins.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace nanoteleop::runner {

enum class LogColumnKind { kInteger, kReal, kExactReal, kText, kOptionalReal };

/// One column of a run log.
struct LogColumn {
  std::string_view name;  ///< as in log.csv, unit-suffixed (docs/conventions.md): "tip_force_N"
  std::string_view unit;  ///< SI unit of the values ("N", "N/m", "J"), "" for a count, flag, label or ratio
  LogColumnKind kind = LogColumnKind::kReal;
};

class RunLog {
 public:
  /// Appends one row's fields in column order; each call fills the next column, the last completes the row.
  /// Calling the setter of another kind than the column's is a programming error (asserted in debug builds).
  class RowAppender {
   public:
    RowAppender& Integer(long long value);
    RowAppender& Real(double value);  ///< a kReal or kExactReal column
    RowAppender& Text(std::string_view value);
    RowAppender& Optional(const std::optional<double>& value);

   private:
    friend class RunLog;
    explicit RowAppender(RunLog* log) : log_(log) {}
    void Next();
    RunLog* log_;
    std::size_t column_ = 0;
  };

  RunLog() = default;
  explicit RunLog(std::span<const LogColumn> columns);

  const std::vector<LogColumn>& columns() const { return columns_; }
  /// Index of the column named `name`, nullopt when absent.
  std::optional<std::size_t> Find(std::string_view name) const;
  /// Rows appended so far (stored or dropped).
  std::size_t rows() const { return rows_; }
  /// The first row still in memory (0 unless DropStoredRows was called).
  std::size_t first_stored_row() const { return first_stored_row_; }

  /// Reserves memory for `rows` more rows.
  void Reserve(std::size_t rows);
  RowAppender AppendRow() { return RowAppender(this); }
  /// Forgets the stored rows (capacity is kept); rows() is unchanged.
  void DropStoredRows();

  /// The stored values of a numeric column (integer, real, exact real, optional real: NaN where absent), row
  /// first_stored_row() first; nullopt for a text column or a name that is not a column.
  std::optional<std::span<const double>> Numbers(std::string_view name) const;
  /// The text of a text column at `row` (absolute row index, stored).
  std::string_view Text(std::size_t column, std::size_t row) const;
  /// Whether an optional column's value at `row` is present (always true for the other kinds).
  bool Present(std::size_t column, std::size_t row) const;

  /// The header line, without '\n'.
  std::string Header() const;
  /// Appends the text of one field (absolute row index, stored) to `out`: the one formatting function.
  void AppendField(std::string& out, std::size_t column, std::size_t row) const;
  /// Appends the row's line, '\n' included.
  void AppendLine(std::string& out, std::size_t row) const;

 private:
  struct ColumnValues {
    std::vector<double> numbers;             // numeric kinds
    std::vector<unsigned char> present;      // kOptionalReal
    std::vector<std::uint32_t> codes;        // kText: index into `labels`
    std::vector<std::string> labels;         // kText: each distinct value once
  };
  std::size_t Stored(std::size_t row) const { return row - first_stored_row_; }

  std::vector<LogColumn> columns_;
  std::vector<ColumnValues> values_;
  std::size_t rows_ = 0;
  std::size_t first_stored_row_ = 0;
};

}  // namespace nanoteleop::runner
