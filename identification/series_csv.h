#pragma once
/// Column time series from a CSV/TSV log (piezo voltage–displacement records, deflection noise series), for the
/// non-force-curve models of `nanoteleop identify` (docs/identify.md).
///
/// File: a table as common::CsvTable reads it (common/csv_table.h: `#` comment lines, one header line of column
/// names, then rows; the delimiter detected on the header line; fields may be double-quoted). A column is named by
/// its header text or by its 1-based index `#3`. Each requested quantity comes from a `CsvColumn` (readers.h)
/// whose unit (any common::ParseQuantity unit, e.g. "um", "mV", "ms") must have the quantity's dimension; an
/// empty unit means SI. A length in volts (deflection logged in V) is converted with the given sensitivity (m/V).
/// Values returned are SI (m, V, s).
///
/// Refusals, one line each (AfmDataError for the data, OptionError for the mapping, common::ValidationError for
/// the table's format, common::IoError for a file that cannot be opened), naming the options by their library
/// names (kSeriesColumnsOption, kSeriesSensitivityOption):
///   a required quantity without a mapping (`piezo-bouc-wen needs SeriesIdentifyOptions.columns
///   voltage=COLUMN:UNIT ...`, which `nanoteleop identify` prints as `needs --column voltage=COLUMN:UNIT ...`),
///   a mapped column missing from the header, a row without a finite number in a used column (NaN, empty,
///   text), a unit of the wrong dimension, a time column that does not strictly increase.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/quantity.h"
#include "identification/option_message.h"
#include "identification/readers.h"

namespace nanoteleop::identification {

/// The options the series messages name, as OptionMessage fields: SeriesIdentifyOptions (pipeline.h) holds the
/// mapping and the sensitivity that ReadSeriesCsv is given.
inline constexpr std::string_view kSeriesColumnsOption = "SeriesIdentifyOptions.columns";
inline constexpr std::string_view kSeriesSensitivityOption = "SeriesIdentifyOptions.sensitivity_m_per_V";

/// One quantity wanted from the log.
struct SeriesRequest {
  std::string quantity;          ///< "voltage", "displacement", "deflection", "time", …
  common::Dimension dimension;   ///< SI dimension of the values returned.
  bool required = true;
  std::string example;           ///< shown in the "needs a mapping" message, e.g. "voltage=V:V"
};

struct SeriesData {
  std::vector<std::vector<double>> values;  ///< one vector per request (empty for an absent optional one), SI
  std::vector<bool> present;                ///< per request
  std::size_t rows = 0;
};

/// Reads the requested columns of `path`. `model` names the command's model in the mapping messages. A "time"
/// request that is present must strictly increase (else AfmDataError naming the row).
SeriesData ReadSeriesCsv(const std::string& path, const std::vector<CsvColumn>& columns,
                         const std::vector<SeriesRequest>& requests, const std::string& model,
                         std::optional<double> sensitivity_m_per_V = std::nullopt);

}  // namespace nanoteleop::identification
