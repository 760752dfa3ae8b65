#include "identification/readers.h"

#include <string>
#include <utility>

#include "common/validation.h"
#include "identification/reader_common.h"

namespace nanoteleop::identification {

using reader_detail::EndsWith;
using reader_detail::StartsWith;
using reader_detail::ToLower;

void ReaderOptions::ValidateOrThrow() const {
  const common::Validator v("ReaderOptions");
  if (spring_constant_N_per_m) v.Positive("spring_constant", *spring_constant_N_per_m, "N/m");
  if (sensitivity_m_per_V) v.Positive("sensitivity", *sensitivity_m_per_V, "m/V");
  if (delimiter && *delimiter != ',' && *delimiter != '\t' && *delimiter != ';') {
    throw common::ValidationError("ReaderOptions.delimiter ('" + std::string(1, *delimiter) +
                                  "') must be ',', '\\t', ';' or unset (auto)");
  }
}

AfmFileFormat DetectAfmFileFormat(std::string_view path, std::string_view leading_bytes) {
  if (StartsWith(leading_bytes, std::string_view("PK\x03\x04", 4))) return AfmFileFormat::kJpkForce;
  if (leading_bytes.size() >= 2) {
    const auto b0 = static_cast<unsigned char>(leading_bytes[0]);
    const auto b1 = static_cast<unsigned char>(leading_bytes[1]);
    if ((b0 == 5 && b1 == 0) || (b0 == 0 && b1 == 5)) return AfmFileFormat::kIgorIbw;
  }
  if (StartsWith(leading_bytes, "# afmformats")) return AfmFileFormat::kAfmformatsTab;
  if (StartsWith(leading_bytes, "Force-Distance Curve")) return AfmFileFormat::kAfmWorkshopCsv;
  const std::string lower = ToLower(path);
  if (EndsWith(lower, ".jpk-force") || EndsWith(lower, ".jpk-force-map") || EndsWith(lower, ".jpk-qi-data") ||
      EndsWith(lower, ".jpk-qi-series")) {
    return AfmFileFormat::kJpkForce;
  }
  if (EndsWith(lower, ".ibw")) return AfmFileFormat::kIgorIbw;
  if (EndsWith(lower, ".tab")) return AfmFileFormat::kAfmformatsTab;
  if (EndsWith(lower, ".csv") || EndsWith(lower, ".tsv") || EndsWith(lower, ".txt")) return AfmFileFormat::kCsv;
  return AfmFileFormat::kUnknown;
}

namespace {

AfmFile SingleCurveFile(AfmCurve curve) {
  AfmFile file;
  file.source_file = curve.metadata.source_file;
  file.format = curve.metadata.format;
  file.curves.push_back(std::move(curve));
  return file;
}

// Every curve of `path`; with `single_curve_only` a multi-curve file is refused before it is decoded.
AfmFile ReadFile(const std::string& path, const ReaderOptions& options, bool single_curve_only) {
  options.ValidateOrThrow();
  const reader_detail::FileBytes file = reader_detail::ReadFileBytes(path);
  const std::string_view bytes = file.view();
  switch (DetectAfmFileFormat(path, bytes.substr(0, 64))) {
    case AfmFileFormat::kJpkForce:
      return single_curve_only ? SingleCurveFile(ParseJpkForce(bytes, path, options))
                               : ParseJpkFile(bytes, path, options);
    case AfmFileFormat::kIgorIbw: return SingleCurveFile(ParseIgorIbw(bytes, path, options));
    case AfmFileFormat::kAfmformatsTab: return SingleCurveFile(ParseAfmformatsTab(bytes, path, options));
    case AfmFileFormat::kAfmWorkshopCsv: return SingleCurveFile(ParseAfmWorkshopCsv(bytes, path, options));
    case AfmFileFormat::kCsv: return SingleCurveFile(ParseGenericCsv(bytes, path, options));
    case AfmFileFormat::kUnknown: break;
  }
  ThrowAfmDataError(FileNameOf(path),
                    "unknown force-curve format; supported: JPK (.jpk-force, .jpk-force-map, .jpk-qi-data, "
                    ".jpk-qi-series), .ibw, .tab (afmformats), AFM Workshop .csv and generic .csv/.tsv with a column "
                    "mapping");
}

}  // namespace

AfmCurve ReadAfmCurve(const std::string& path, const ReaderOptions& options) {
  return std::move(ReadFile(path, options, true).curves.front());
}

AfmFile ReadAfmFile(const std::string& path, const ReaderOptions& options) {
  return ReadFile(path, options, false);
}

}  // namespace nanoteleop::identification
