#pragma once
/// Readers of AFM force-curve files into `AfmCurve` (afm_curve.h, normalised SI and sign conventions).
///
/// Formats (detected by content first, then by extension):
///   * JPK `.jpk-force` (ZIP; reader_jpk.cc): header.properties, shared-data/header.properties, and
///     segments/N/segment-header.properties (Java .properties) plus segments/N/channels/*.dat, raw big-endian
///     int32/int16/float32/float64 samples. Each channel's conversion chain is evaluated as the file describes it:
///     the encoder maps raw → base slot (volts for vDeflection/height), and each conversion
///     `<slot>.base-calibration-slot` / `scaling.offset` / `scaling.multiplier` (style offsetmultiplier:
///     value = multiplier·x + offset) maps its base slot to its own; vDeflection is taken to slot "distance"
///     (the multiplier is the sensitivity, m/V) and then "force" (the multiplier is the spring constant, N/m).
///     Heights use the channel's `conversions.default` slot. Channels: height → height (piezo),
///     capacitiveSensorHeight / measuredHeight → height (measured), vDeflection → deflection.
///     Spring constant/sensitivity from ReaderOptions replace the file's force/distance multipliers.
///     Segment style and name: the segment header's `force-segment-header.settings.style`, else the shared
///     `force-segment-header-info.<i>.settings.style` its `force-segment-header-info.*` names, else the main
///     header's `<type>.header.force-settings.segment.<n>.style` (2015 software). A header declaring more
///     segments than the archive holds: the segments present are read and a warning says so.
///     Height (measured): the first of capacitiveSensorHeight, measuredHeight the segment lists.
///   * JPK maps (same reader): `.jpk-force-map` (type force-scan-map) and `.jpk-qi-data` (quantitative-imaging-map)
///     hold one series per pixel under index/<n>/ (header.properties with `<series type>.header.position.x/y` and
///     `position-index`, segments/...), shared-data/header.properties once for all; the main header's
///     `position-pattern.grid.*` gives the shape (ilength × jlength), size (ulength, vlength) and centre.
///     Grid index: x = position-index mod ilength, y = position-index div ilength, x mirrored on odd rows when
///     `position-pattern.back-and-forth=true` (the afmformats convention). `.jpk-qi-series` is one
///     quantitative-imaging-series curve (position, no grid).
///   * Asylum Research Igor binary wave `.ibw` (version 5, either byte order; reader_ibw.cc): the 2-D wave's
///     columns are channels named by the dimension labels (Raw = nominal z piezo, ZSnsr = z sensor,
///     Defl = deflection in m, DeflV = deflection in V); the wave note holds `Key: value` lines (SpringConstant,
///     InvOLS, TriggerPoint = setpoint, Date, Time, Indexes/Direction = segment boundaries). Raw and ZSnsr
///     count extension toward the sample and are negated. A user sensitivity rescales Defl by s_user/InvOLS.
///   * afmformats `.tab` export (reader_tab.cc): `#` comment lines with a JSON metadata block between
///     `# BEGIN METADATA` and `# END METADATA`, a `# `-prefixed tab-separated column-name line, then rows
///     (force, height (measured), height (piezo), segment = False/True for approach/retract, time), already SI.
///     Rows are those after the column-name line (version 0.13.3 glues one row onto that comment line; it is part
///     of the comment, as afmformats reads it, and the row count then equals the header's "point count").
///   * AFM Workshop CSV (reader_csv.cc): a text header of `Key:<tab>value` lines ("Software Version", "Date",
///     "Time", "Force Constant, nN/nm", "Light Lever Gain, mV/nm"), then columns "Extend Z-Sense(nm)",
///     "Extend T-B(V)", "Retract Z-Sense(nm)", "Retract T-B(V)". The software writes 1.000000 for both constants
///     when they were never calibrated; that pair is refused as "missing" unless ReaderOptions supplies them.
///     Deflection = T-B·sensitivity (m), force = k·deflection, height (measured) = −Z-Sense.
///   * Generic CSV/TSV (reader_csv.cc) with a column mapping (ReaderOptions::csv_columns).
///
/// Errors: every refusal is one line, `<file name>: <what>; <how to fix>` (AfmDataError, afm_curve.h), e.g.
/// `fmt-jpk-fd_single-modified_2023.jpk-force: spring constant missing from the file; give --spring-constant`.
/// Every returned curve has passed AfmCurve::ValidateOrThrow(2).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "identification/afm_curve.h"

namespace nanoteleop::identification {

/// One column of a generic CSV: which quantity it holds, its header name (or 1-based index "#3"), and its unit.
/// Quantities: "time" (s), "height" or "height (piezo)" (m), "height (measured)" (m), "deflection" (m, or V with a
/// sensitivity), "force" (N), "segment" (dimensionless: 0/1, False/True, or approach/extend/retract text).
/// `unit` is any common::ParseQuantity unit ("nN", "um", "ms", "V"); empty means SI (or dimensionless segment).
struct CsvColumn {
  std::string quantity;
  std::string column;
  std::string unit;
};

/// How the heights of a generic CSV are oriented.
enum class HeightDirection {
  kAuto,          ///< choose the sign so that the height decreases over the approach segment
  kUpward,        ///< heights grow away from the sample (JPK, afmformats)
  kTowardSample,  ///< heights grow toward the sample (piezo extension; Asylum ZSnsr); negated on reading
};

struct ReaderOptions {
  std::optional<double> spring_constant_N_per_m;  ///< overrides the file's value (N/m, > 0)
  std::optional<double> sensitivity_m_per_V;      ///< overrides the file's deflection sensitivity (m/V, > 0)
  std::vector<CsvColumn> csv_columns;             ///< generic CSV mapping; ignored for other formats
  std::optional<char> delimiter;                  ///< generic CSV: ',', '\t', ';' or nullopt = auto-detect
  HeightDirection csv_height_direction = HeightDirection::kAuto;

  /// Throws common::ValidationError ("ReaderOptions.spring_constant (-1 N/m) must be > 0").
  void ValidateOrThrow() const;
};

/// The ReaderOptions members that reader and preprocessing refusals ask for, as OptionMessage fields
/// (`curve.ibw: spring constant missing from the file (...); give ReaderOptions.spring_constant_N_per_m`).
inline constexpr std::string_view kSpringConstantOption = "ReaderOptions.spring_constant_N_per_m";
inline constexpr std::string_view kSensitivityOption = "ReaderOptions.sensitivity_m_per_V";
inline constexpr std::string_view kCsvColumnsOption = "ReaderOptions.csv_columns";

/// Makes a CsvColumn from a unit string: `MakeCsvColumn("force", "F", "nN")`.
inline CsvColumn MakeCsvColumn(std::string quantity, std::string column, std::string unit) {
  return CsvColumn{std::move(quantity), std::move(column), std::move(unit)};
}

enum class AfmFileFormat { kJpkForce, kIgorIbw, kAfmformatsTab, kAfmWorkshopCsv, kCsv, kUnknown };

/// Detects the format from the leading bytes (ZIP magic, Igor v5 header, "# afmformats", "Force-Distance Curve")
/// and, failing that, from the extension (.jpk-force, .jpk-force-map, .jpk-qi-data, .jpk-qi-series, .ibw, .tab,
/// .csv/.tsv/.txt). kJpkForce covers every JPK archive; the JPK reader tells the kinds apart by the `type` of
/// header.properties.
AfmFileFormat DetectAfmFileFormat(std::string_view path, std::string_view leading_bytes);

/// Every curve of a file, in file order (`curves[i].metadata.index == i`).
struct AfmFile {
  std::string source_file;  ///< the path as given
  std::string format;       ///< AfmMetadata::format of its curves
  std::vector<AfmCurve> curves;
};

/// Reads every curve of `path` (any supported format; force and QI maps hold one curve per pixel, each with its
/// grid index, position and the map's grid in its metadata). Throws like ReadAfmCurve.
AfmFile ReadAfmFile(const std::string& path, const ReaderOptions& options = {});

/// Reads the single curve of `path` (any supported format). Throws AfmDataError (unreadable file, missing or
/// contradictory metadata, unusable data) or common::ValidationError (bad options). A file holding several curves
/// (a force or QI map) is refused before any curve is decoded, naming how many it holds and ReadAfmFile
/// (`map.jpk-force-map: the file holds 4 curves (a jpk-force-map); read them with ReadAfmFile`): a fit of curve 0
/// alone would pass for the map's answer.
AfmCurve ReadAfmCurve(const std::string& path, const ReaderOptions& options = {});

/// Format-specific entry points on file contents already in memory; `source_path` is recorded in the metadata
/// and names the file in messages.
/// ParseJpkForce reads single-curve JPK files and refuses maps like ReadAfmCurve; ParseJpkFile reads any.
AfmCurve ParseJpkForce(std::string_view bytes, const std::string& source_path, const ReaderOptions& options);
AfmFile ParseJpkFile(std::string_view bytes, const std::string& source_path, const ReaderOptions& options);
AfmCurve ParseIgorIbw(std::string_view bytes, const std::string& source_path, const ReaderOptions& options);
AfmCurve ParseAfmformatsTab(std::string_view text, const std::string& source_path, const ReaderOptions& options);
AfmCurve ParseAfmWorkshopCsv(std::string_view text, const std::string& source_path, const ReaderOptions& options);
AfmCurve ParseGenericCsv(std::string_view text, const std::string& source_path, const ReaderOptions& options);

}  // namespace nanoteleop::identification
