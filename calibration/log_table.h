#pragma once
/// The tables of the scenario fit (calibration/scenario_fit.h): a logged data file and the simulated log.csv, read
/// with the libraries' one table reader, common::CsvTable (common/csv_table.h: format and messages).

#include <string_view>

#include "common/csv_table.h"
#include "common/quantity.h"

namespace nanoteleop::calibration {

using LogTable = common::CsvTable;
using common::ParseCsvTable;
using common::ReadCsvTable;

/// The dimension a log column's name declares by its unit suffix (_N, _m, _s, _J, _Pa, _V, _Hz, as `nanoteleop run`
/// names them); dimensionless for none of these.
common::Dimension ColumnDimension(std::string_view column);

}  // namespace nanoteleop::calibration
