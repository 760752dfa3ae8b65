#include "calibration/log_table.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/validation.h"
#include "identification/series_csv.h"

namespace nanoteleop::calibration {
namespace {

double ParseNumber(const std::string& field) {
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size()) return std::numeric_limits<double>::quiet_NaN();
  return value;
}

}  // namespace

std::optional<std::size_t> LogTable::Find(std::string_view column) const {
  if (column.size() > 1 && column[0] == '#') {
    const long index = std::strtol(std::string(column.substr(1)).c_str(), nullptr, 10);
    if (index >= 1 && static_cast<std::size_t>(index) <= columns.size()) return static_cast<std::size_t>(index - 1);
    return std::nullopt;
  }
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == column) return i;
  }
  return std::nullopt;
}

std::string LogTable::ColumnList() const {
  std::string out;
  for (const auto& c : columns) out += (out.empty() ? "" : ", ") + c;
  return out;
}

LogTable ParseCsvTable(std::string_view text, std::string source, std::string_view text_column) {
  LogTable table;
  table.source = std::move(source);
  std::size_t text_index = std::numeric_limits<std::size_t>::max();
  char delimiter = ',';
  bool have_header = false;
  std::size_t line_number = 0;
  std::size_t position = 0;
  while (position <= text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') {
      if (end == text.size()) break;
      continue;
    }
    if (!have_header) {
      delimiter = line.find('\t') != std::string_view::npos ? '\t' : line.find(';') != std::string_view::npos ? ';' : ',';
      table.columns = identification::SplitCsvRow(line, delimiter);
      table.numeric.assign(table.columns.size(), {});
      if (const auto found = table.Find(text_column); found && !text_column.empty()) text_index = *found;
      have_header = true;
    } else {
      const std::vector<std::string> fields = identification::SplitCsvRow(line, delimiter);
      if (fields.size() != table.columns.size()) {
        throw common::ValidationError(table.source + ": line " + std::to_string(line_number) + " has " +
                                      std::to_string(fields.size()) + " fields, the header " +
                                      std::to_string(table.columns.size()) + "; fix the file");
      }
      for (std::size_t c = 0; c < fields.size(); ++c) table.numeric[c].push_back(ParseNumber(fields[c]));
      if (text_index < fields.size()) table.text.push_back(fields[text_index]);
    }
    if (end == text.size()) break;
  }
  if (!have_header) throw common::ValidationError(table.source + ": no header line; the first line must name the columns");
  return table;
}

LogTable ReadCsvTable(const std::string& path, std::string_view text_column) {
  const std::string name = std::filesystem::path(path).filename().string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::ValidationError(name + ": cannot open the file; check the path");
  std::ostringstream contents;
  contents << in.rdbuf();
  return ParseCsvTable(contents.str(), name, text_column);
}

common::Dimension ColumnDimension(std::string_view column) {
  namespace d = common::dimensions;
  struct Suffix {
    std::string_view text;
    common::Dimension dimension;
  };
  static constexpr Suffix kSuffixes[] = {{"_N", d::kForce},   {"_m", d::kLength},  {"_s", d::kTime},
                                         {"_J", d::kEnergy},  {"_Pa", d::kPressure}, {"_V", d::kVoltage},
                                         {"_Hz", d::kFrequency}};
  for (const auto& suffix : kSuffixes) {
    if (column.size() > suffix.text.size() && column.substr(column.size() - suffix.text.size()) == suffix.text) {
      return suffix.dimension;
    }
  }
  return d::kDimensionless;
}


}  // namespace nanoteleop::calibration
