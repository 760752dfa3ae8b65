#include "calibration/log_table.h"

namespace nanoteleop::calibration {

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
