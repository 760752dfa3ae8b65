// Column time series from CSV/TSV logs (series_csv.h).
#include "identification/series_csv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "common/text.h"
#include "common/validation.h"
#include "identification/afm_curve.h"

namespace nanoteleop::identification {
namespace {

std::string Describe(const CsvColumn& c) {
  return "--column " + c.quantity + "=" + c.column + (c.unit.empty() ? "" : ":" + c.unit);
}

}  // namespace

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
  for (auto& f : fields) f = std::string(common::Trim(f));
  return fields;
}

SeriesData ReadSeriesCsv(const std::string& path, const std::vector<CsvColumn>& columns,
                         const std::vector<SeriesRequest>& requests, const std::string& model,
                         std::optional<double> sensitivity_m_per_V) {
  const std::string name = FileNameOf(path);
  std::vector<const CsvColumn*> mapped(requests.size(), nullptr);
  for (std::size_t r = 0; r < requests.size(); ++r) {
    for (const auto& c : columns) {
      if (c.quantity == requests[r].quantity) mapped[r] = &c;
    }
    if (mapped[r] == nullptr && requests[r].required) {
      throw common::ValidationError(model + " needs --column " + requests[r].quantity + "=COLUMN:UNIT (e.g. --column " +
                                    requests[r].example + ")");
    }
  }
  // Unit factors first: a wrong unit is a mapping error whatever the file holds.
  std::vector<double> factor(requests.size(), 1.0);
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const CsvColumn* c = mapped[r];
    if (c == nullptr || c->unit.empty()) continue;
    const common::Quantity q = common::ParseQuantity("1 " + c->unit);
    if (q.dimension == requests[r].dimension) {
      factor[r] = q.value;
    } else if (requests[r].dimension == common::dimensions::kLength && q.dimension == common::dimensions::kVoltage) {
      if (!sensitivity_m_per_V) {
        ThrowAfmDataError(name, requests[r].quantity + " in volts needs a sensitivity; give --sensitivity");
      }
      factor[r] = q.value * *sensitivity_m_per_V;
    } else {
      throw common::ValidationError(Describe(*c) + ": " + common::DimensionMismatch(q, requests[r].dimension));
    }
  }

  std::ifstream in(path);
  if (!in) ThrowAfmDataError(name, "cannot open the file; check the path");
  std::string line;
  std::vector<std::string> header;
  char delimiter = ',';
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    delimiter = line.find('\t') != std::string::npos ? '\t' : line.find(';') != std::string::npos ? ';' : ',';
    header = SplitCsvRow(line, delimiter);
    break;
  }
  if (header.empty()) ThrowAfmDataError(name, "no header line; the first non-comment line must name the columns");
  std::vector<std::size_t> index(requests.size(), 0);
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const CsvColumn* c = mapped[r];
    if (c == nullptr) continue;
    bool found = false;
    if (!c->column.empty() && c->column[0] == '#') {
      const long i = std::strtol(c->column.c_str() + 1, nullptr, 10);
      if (i >= 1 && static_cast<std::size_t>(i) <= header.size()) {
        index[r] = static_cast<std::size_t>(i - 1);
        found = true;
      }
    }
    for (std::size_t i = 0; i < header.size() && !found; ++i) {
      if (header[i] == c->column) {
        index[r] = i;
        found = true;
      }
    }
    if (!found) ThrowAfmDataError(name, "no column '" + c->column + "' (" + Describe(*c) + "); check --column");
  }

  SeriesData data;
  data.values.resize(requests.size());
  data.present.resize(requests.size());
  for (std::size_t r = 0; r < requests.size(); ++r) data.present[r] = mapped[r] != nullptr;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    ++row;
    const auto fields = SplitCsvRow(line, delimiter);
    for (std::size_t r = 0; r < requests.size(); ++r) {
      if (mapped[r] == nullptr) continue;
      const std::size_t i = index[r];
      char* end = nullptr;
      const double v = i < fields.size() ? std::strtod(fields[i].c_str(), &end) : NAN;
      if (i >= fields.size() || fields[i].empty() || end != fields[i].c_str() + fields[i].size() || !std::isfinite(v)) {
        ThrowAfmDataError(name, "data row " + std::to_string(row) + " has no finite number in column '" + header[i] +
                                    "' (" + (i < fields.size() ? "'" + fields[i] + "'" : "missing field") +
                                    "); remove or fix the row");
      }
      data.values[r].push_back(v * factor[r]);
    }
  }
  data.rows = row;
  for (std::size_t r = 0; r < requests.size(); ++r) {
    if (mapped[r] == nullptr || requests[r].quantity != "time") continue;
    const std::vector<double>& t = data.values[r];
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (!(t[k] > t[k - 1])) {
        ThrowAfmDataError(name, "time does not increase at data row " + std::to_string(k + 1) + " (" +
                                    common::FormatQuantity(t[k - 1], "s") + " then " +
                                    common::FormatQuantity(t[k], "s") + "); sort the log by time");
      }
    }
  }
  return data;
}

}  // namespace nanoteleop::identification
