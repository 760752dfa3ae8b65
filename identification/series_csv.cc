// Column time series from CSV/TSV logs (series_csv.h).
#include "identification/series_csv.h"

#include <cmath>

#include "common/csv_table.h"
#include "common/validation.h"
#include "identification/afm_curve.h"

namespace nanoteleop::identification {
namespace {

// "<columns option> voltage=U:V": the mapping as the options hold it.
OptionMessage Describe(const CsvColumn& c) {
  return OptionMessage().Field(kSeriesColumnsOption).Text(" " + c.quantity + "=" + c.column +
                                                          (c.unit.empty() ? "" : ":" + c.unit));
}

}  // namespace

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
      throw OptionError(OptionMessage()
                            .Text(model + " needs ")
                            .Field(kSeriesColumnsOption)
                            .Text(" " + requests[r].quantity + "=COLUMN:UNIT (e.g. ")
                            .Field(kSeriesColumnsOption)
                            .Text(" " + requests[r].example + ")"));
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
        ThrowAfmDataError(name, OptionMessage()
                                    .Text(requests[r].quantity + " in volts needs a sensitivity; give ")
                                    .Field(kSeriesSensitivityOption));
      }
      factor[r] = q.value * *sensitivity_m_per_V;
    } else {
      throw OptionError(Describe(*c).Text(": " + common::DimensionMismatch(q, requests[r].dimension)));
    }
  }

  const common::CsvTable table = common::ReadCsvTable(path);
  std::vector<std::size_t> index(requests.size(), 0);
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const CsvColumn* c = mapped[r];
    if (c == nullptr) continue;
    const std::optional<std::size_t> found = table.Find(c->column);
    if (!found) {
      ThrowAfmDataError(name, OptionMessage()
                                  .Text("no column '" + c->column + "' (")
                                  .Append(Describe(*c))
                                  .Text("); check ")
                                  .Field(kSeriesColumnsOption));
    }
    index[r] = *found;
  }

  SeriesData data;
  data.values.resize(requests.size());
  data.present.resize(requests.size());
  for (std::size_t r = 0; r < requests.size(); ++r) data.present[r] = mapped[r] != nullptr;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    for (std::size_t r = 0; r < requests.size(); ++r) {
      if (mapped[r] == nullptr) continue;
      const double v = table.numeric[index[r]][row];
      if (!std::isfinite(v)) {
        ThrowAfmDataError(name, "data row " + std::to_string(row + 1) + " has no finite number in column '" +
                                    table.columns[index[r]] + "' (" +
                                    (std::isnan(v) ? "text, empty or NaN" : v > 0 ? "inf" : "-inf") +
                                    "); remove or fix the row");
      }
      data.values[r].push_back(v * factor[r]);
    }
  }
  data.rows = table.rows();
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
