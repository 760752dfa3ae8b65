#include "common/csv_table.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/text.h"

namespace nanoteleop::common {

std::optional<std::size_t> CsvTable::Find(std::string_view column) const {
  if (column.size() > 1 && column[0] == '#') {
    const std::optional<long> index = ParseInteger(column.substr(1));
    if (index && *index >= 1 && static_cast<std::size_t>(*index) <= columns.size()) {
      return static_cast<std::size_t>(*index - 1);
    }
    return std::nullopt;
  }
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == column) return i;
  }
  return std::nullopt;
}

std::string CsvTable::ColumnList() const {
  std::string out;
  for (const auto& c : columns) out += (out.empty() ? "" : ", ") + c;
  return out;
}

std::vector<std::string> SplitCsvRow(std::string_view line, char delimiter) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == delimiter && !quoted) {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(field);
  for (auto& f : fields) f = std::string(Trim(f));
  return fields;
}

CsvTable ParseCsvTable(std::string_view text, std::string source, std::string_view text_column) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  CsvTable table;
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
    if (line.empty() || line[0] == '#') continue;
    if (!have_header) {
      delimiter = line.find('\t') != std::string_view::npos  ? '\t'
                  : line.find(';') != std::string_view::npos ? ';'
                                                             : ',';
      table.columns = SplitCsvRow(line, delimiter);
      table.numeric.assign(table.columns.size(), {});
      if (const auto found = table.Find(text_column); found && !text_column.empty()) text_index = *found;
      have_header = true;
      continue;
    }
    const std::vector<std::string> fields = SplitCsvRow(line, delimiter);
    if (fields.size() != table.columns.size()) {
      throw ValidationError(table.source + ": line " + std::to_string(line_number) + " has " +
                            std::to_string(fields.size()) + " fields, the header " +
                            std::to_string(table.columns.size()) + "; fix the file");
    }
    for (std::size_t c = 0; c < fields.size(); ++c) table.numeric[c].push_back(ParseDouble(fields[c]).value_or(kNaN));
    if (text_index < fields.size()) table.text.push_back(fields[text_index]);
  }
  if (!have_header) {
    throw ValidationError(table.source + ": no header line; the first line that is not a comment must name the columns");
  }
  return table;
}

CsvTable ReadCsvTable(const std::string& path, std::string_view text_column) {
  const std::string name = std::filesystem::path(path).filename().string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name + ": cannot open the file; check the path");
  std::ostringstream contents;
  contents << in.rdbuf();
  return ParseCsvTable(contents.str(), name, text_column);
}

}  // namespace nanoteleop::common
