#pragma once
/// The in-memory AFM force curve that every reader in identification/ produces and the preprocessing and fitting
/// code consumes.
///
/// Layout: a curve is a list of segments in file order (approach, [pause], retract, ...); each segment holds
/// equally long arrays of SI samples. "Index i over the curve" means index i over the concatenated segments in
/// file order (approach then retract), as the afmformats tools count it.
///
/// Normalised sign convention (docs/conventions.md; every reader converts the vendor's convention to this):
///   * heights (`height_piezo_m`, `height_measured_m`) are the cantilever-base (z-piezo) position measured
///     *upward*, away from the sample, in m: they decrease during the approach. (Asylum's ZSnsr/Raw and AFM
///     Workshop's Z-Sense count extension toward the sample and are negated; JPK's height is already upward.)
///   * `deflection_m` δ = z_tip − z_base, in m, > 0 when the cantilever bends away from the sample (repulsive).
///   * `force_N` F = k_c·δ, in N, > 0 repulsive, < 0 attractive (so the force rises toward contact on approach).
///   * `tip_position_m` = height + δ (upward tip-apex position, in m). In the vendors' toward-sample frame
///     (height counted as extension e = −height) this is the familiar "tip position = height − deflection"
///     up to the overall sign: tip_position_m = −(e − δ). Out of contact it follows the height; in contact with a
///     rigid sample it stays constant. The height used is `height_measured_m` when present, else
///     `height_piezo_m`.
/// Raw instrument offsets are kept: the force is not baseline-corrected here (see preprocess.h).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/validation.h"
#include "identification/option_message.h"

namespace nanoteleop::identification {

/// Thrown by readers and preprocessing for unreadable, inconsistent or unusable data. One user-facing line:
/// `<source>: <what is wrong>; <how to fix it>`, e.g.
/// `fmt-jpk-fd_single-modified_2023.jpk-force: spring constant missing from the file; give --spring-constant`.
/// Derives from common::ValidationError so callers that catch configuration errors catch it too. A refusal that
/// names an option to give names it by its library name (`give ReaderOptions.spring_constant_N_per_m`) as a field
/// of message(), which a front end renders with its own name for it (`give --spring-constant`).
class AfmDataError : public common::ValidationError {
 public:
  explicit AfmDataError(const std::string& what);
  /// what() is message.Plain().
  explicit AfmDataError(OptionMessage message);
  /// The message, its option fields kept apart (plain text only when it names no option).
  const OptionMessage& message() const { return message_; }

 private:
  OptionMessage message_;
};

/// [[noreturn]] helper: throws AfmDataError("<source>: <message>").
[[noreturn]] void ThrowAfmDataError(std::string_view source, std::string_view message);
/// [[noreturn]] helper: throws AfmDataError("<source>: " + message), the message's option fields kept.
[[noreturn]] void ThrowAfmDataError(std::string_view source, const OptionMessage& message);

/// What the cantilever base does in a segment.
enum class SegmentKind {
  kApproach,  ///< extend: moving toward the sample, the force rises toward contact
  kRetract,   ///< moving away from the sample
  kPause,     ///< dwell at constant height or force
  kUnknown,
};

/// "approach", "retract", "pause", "unknown".
std::string_view SegmentKindName(SegmentKind kind) noexcept;

/// The channels of a segment, for generic access (`AfmSegment::Channel`, `ConcatenateChannel`).
enum class AfmChannel { kTime, kHeightPiezo, kHeightMeasured, kDeflection, kForce, kTipPosition };

/// "time", "height (piezo)", "height (measured)", "deflection", "force", "tip position".
std::string_view AfmChannelName(AfmChannel channel) noexcept;

/// One segment of a force curve. All non-empty arrays have the same length `size()`.
struct AfmSegment {
  SegmentKind kind = SegmentKind::kUnknown;
  std::string name;  ///< the vendor's segment name ("extend-cellhesion200", "approach", ...), for messages

  std::vector<double> time_s;             ///< time since the start of the curve, s; empty if the file has none
  std::vector<double> height_piezo_m;     ///< nominal z-piezo position (upward), m; empty only if the
                                          ///< instrument records a z sensor alone (AFM Workshop)
  std::vector<double> height_measured_m;  ///< z-sensor position (upward), m; empty if absent
  std::vector<double> deflection_m;       ///< cantilever deflection, m (> 0 repulsive); always present
  std::vector<double> force_N;            ///< k_c·deflection, N (> 0 repulsive); always present
  std::vector<double> tip_position_m;     ///< height + deflection (upward), m; always present

  /// Number of samples (length of `force_N`).
  std::size_t size() const { return force_N.size(); }
  /// The height the tip position is built from: `height_measured_m` if present, else `height_piezo_m`.
  const std::vector<double>& height_m() const {
    return height_measured_m.empty() ? height_piezo_m : height_measured_m;
  }
  /// The array of `channel` (possibly empty).
  const std::vector<double>& Channel(AfmChannel channel) const;
};

/// The grid of a force map, as its file declares it.
struct AfmGrid {
  std::size_t shape_x = 0;  ///< pixels along x (JPK grid.ilength)
  std::size_t shape_y = 0;  ///< pixels along y (JPK grid.jlength)
  double size_x_m = 0.0;    ///< edge length along x (JPK grid.ulength), m
  double size_y_m = 0.0;    ///< edge length along y (JPK grid.vlength), m
  double center_x_m = 0.0;  ///< centre of the grid (JPK grid.xcenter), m
  double center_y_m = 0.0;
};

/// File metadata. std::optional where a file may lack the item.
struct AfmMetadata {
  std::optional<double> spring_constant_N_per_m;  ///< k_c used for force_N, N/m
  std::optional<double> sensitivity_m_per_V;      ///< deflection sensitivity (InvOLS) used for deflection_m, m/V
  bool spring_constant_from_user = false;         ///< true when ReaderOptions overrode or supplied it
  bool sensitivity_from_user = false;

  std::optional<std::string> instrument;        ///< "JPK00758-CellHesion-200", "MFP3D", ...
  std::optional<std::string> software;          ///< "JPK", "Asylum Research", "AFM Workshop", "afmformats"
  std::optional<std::string> software_version;  ///< "4.3.48", "15.00.78", "4.0.0.62"
  std::optional<std::string> date;              ///< ISO "YYYY-MM-DD"
  std::optional<std::string> time;              ///< 24-hour "HH:MM:SS"
  std::optional<double> setpoint;               ///< trigger setpoint in `setpoint_unit`
  std::string setpoint_unit;                    ///< "N", "m", "V" or "" when the file does not say
  std::optional<std::string> imaging_mode;      ///< "force-distance"
  std::optional<std::string> feedback_mode;     ///< "contact", ...
  std::string format;                           ///< "jpk-force", "jpk-force-map", "jpk-qi-data", "jpk-qi-series",
                                                ///< "igor-ibw", "afmformats-tab", "afm-workshop-csv", "csv"
  std::string source_file;                      ///< the path as given (messages use its file name)
  std::optional<double> duration_s;             ///< the curve's recording time (sum of its segment durations), s

  /// Place of the curve in its file (multi-curve files: force maps, QI maps; readers.h ReadAfmFile).
  std::size_t index = 0;                     ///< 0, 1, ... in file order (the afmformats "enum")
  std::optional<std::size_t> grid_index_x;   ///< column of the map pixel (fast scan axis)
  std::optional<std::size_t> grid_index_y;   ///< row of the map pixel
  std::optional<double> position_x_m;        ///< stage/tip-scanner position of the pixel, m
  std::optional<double> position_y_m;
  std::optional<AfmGrid> grid;               ///< the map's grid, when the file has one
  std::string session_id;                    ///< the same for every curve of one file (its file name)
  std::string curve_id;                      ///< unique per curve: "<session id>:<index>"

  /// What the reader noticed but read past (a header declaring more segments than the archive holds, ...).
  std::vector<std::string> warnings;
};

/// A force curve: metadata plus segments in file order.
struct AfmCurve {
  AfmMetadata metadata;
  std::vector<AfmSegment> segments;

  /// Total samples over all segments.
  std::size_t num_points() const;
  /// The first segment of `kind`, or nullptr.
  const AfmSegment* FindSegment(SegmentKind kind) const;
  /// File name of `metadata.source_file` (without directories), or "<memory>" — the prefix of error messages.
  std::string SourceName() const;

  /// Refuses (AfmDataError, one line naming the rule): no segments; a segment with fewer than `min_points`
  /// samples; channels of different lengths; NaN or inf in any channel; missing force/deflection/tip position
  /// or both heights missing.
  void ValidateOrThrow(std::size_t min_points = 2) const;
};

/// `channel` over all segments in file order (the afmformats indexing). Throws AfmDataError if some segment lacks
/// the channel.
std::vector<double> ConcatenateChannel(const AfmCurve& curve, AfmChannel channel);

/// Fills `tip_position_m` = height_m() + deflection_m for every segment (the normalised convention above).
void ComputeTipPosition(AfmCurve& curve);

/// The file name part of `path` ("a/b/c.ibw" → "c.ibw").
std::string FileNameOf(std::string_view path);

}  // namespace nanoteleop::identification
