// JPK .jpk-force reader. Structure as found in the files (see readers.h for the summary):
//   header.properties                      force-scan-series.* (description.instrument, source-software, ...)
//   shared-data/header.properties          lcd-info.<i>.* channel descriptions shared by all segments (optional;
//                                          older files keep them per channel in the segment header)
//   segments/<n>/segment-header.properties force-segment-header.* (duration, num-points, time-stamp,
//                                          settings.style = extend/retract/pause), channels.list,
//                                          channel.<name>.lcd-info.* = <i>, channel.<name>.data.file.name
//   segments/<n>/channels/<name>.dat       raw big-endian samples
// The lcd-info of a channel describes its data type (type = integer-data/short-data/float-data/double-data,
// encoder.type = signedinteger/unsignedinteger/signedshort/unsignedshort), the encoder scaling raw → base
// slot, and a conversion set whose members each name a base-calibration-slot and a linear
// offset/multiplier scaling; `defined=false` means the conversion is absent from the file.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/text.h"
#include "identification/binary_io.h"
#include "identification/reader_common.h"
#include "identification/readers.h"
#include "identification/zip_archive.h"

namespace nanoteleop::identification {
namespace {

using common::ParseDouble;
using common::SplitFields;
using common::Trim;
using reader_detail::FindProperty;
using reader_detail::FormatNumber;
using reader_detail::Properties;
using reader_detail::StartsWith;

// A property group: a Properties map plus a key prefix ("lcd-info.1." or "channel.vDeflection.").
struct Group {
  const Properties* properties = nullptr;
  std::string prefix;

  const std::string* Find(std::string_view key) const {
    return FindProperty(*properties, prefix + std::string(key));
  }
};

struct Linear {
  double multiplier = 1.0;
  double offset = 0.0;
};

class JpkReader {
 public:
  JpkReader(std::string_view bytes, const std::string& path, const ReaderOptions& options)
      : source_(FileNameOf(path)), path_(path), options_(options), zip_(bytes, source_) {}

  AfmCurve Read();

 private:
  [[noreturn]] void Fail(const std::string& message) const { ThrowAfmDataError(source_, message); }
  /// `<what>; give <option>` (a ReaderOptions member, kSpringConstantOption / kSensitivityOption).
  [[noreturn]] void FailGive(const std::string& what, std::string_view option) const {
    reader_detail::ThrowGiveOption(source_, what, option);
  }

  Properties ReadProperties(const std::string& member) const {
    return reader_detail::ParseProperties(zip_.Read(member));
  }

  double Number(const Group& group, std::string_view key, const std::string& what) const {
    const std::string* text = group.Find(key);
    if (text == nullptr) Fail(what + " missing ('" + group.prefix + std::string(key) + "'); the file is incomplete");
    const std::optional<double> value = ParseDouble(*text);
    if (!value) Fail(what + ": '" + *text + "' is not a number");
    return *value;
  }

  Linear Scaling(const Group& group, const std::string& scaling_prefix, const std::string& what) const {
    const std::string* type = group.Find(scaling_prefix + "type");
    const std::string* style = group.Find(scaling_prefix + "style");
    if (type != nullptr && *type != "linear") {
      Fail(what + " uses scaling type '" + *type + "'; only linear scalings are supported");
    }
    if (style != nullptr && *style != "offsetmultiplier") {
      Fail(what + " uses scaling style '" + *style + "'; only offsetmultiplier is supported");
    }
    return Linear{Number(group, scaling_prefix + "multiplier", what + " multiplier"),
                  Number(group, scaling_prefix + "offset", what + " offset")};
  }

  // The chain of linear maps from the base slot to `slot` (applied first to last). Throws MissingSlot when a
  // slot on the way is declared but not defined (defined=false).
  void ConversionChain(const Group& lcd, const std::string& channel, const std::string& slot, int depth,
                       std::vector<Linear>& chain) const {
    if (depth > 16) Fail("channel '" + channel + "': conversion chain is cyclic at slot '" + slot + "'");
    const std::string* base = lcd.Find("conversion-set.conversions.base");
    if (base != nullptr && *base == slot) return;
    const std::string prefix = "conversion-set.conversion." + slot + ".";
    const std::string* defined = lcd.Find(prefix + "defined");
    if (defined == nullptr) {
      Fail("channel '" + channel + "' has no conversion to '" + slot + "'; the file is incomplete");
    }
    if (*defined != "true") throw MissingSlot{slot};
    const std::string* parent = lcd.Find(prefix + "base-calibration-slot");
    if (parent == nullptr) Fail("channel '" + channel + "' conversion '" + slot + "' names no base slot");
    ConversionChain(lcd, channel, *parent, depth + 1, chain);
    Linear step = Scaling(lcd, prefix + "scaling.", "channel '" + channel + "' conversion '" + slot + "'");
    chain.push_back(step);
  }

  struct MissingSlot {
    std::string slot;
  };

  // The lcd-info group of `channel` in segment header `segment`.
  Group LcdGroup(const Properties& segment, const std::string& channel) const {
    const std::string* index = FindProperty(segment, "channel." + channel + ".lcd-info.*");
    if (index != nullptr) {
      if (!shared_) Fail("channel '" + channel + "' refers to shared-data, which the archive lacks");
      return Group{&*shared_, "lcd-info." + std::string(Trim(*index)) + "."};
    }
    return Group{&segment, "channel." + channel + "."};
  }

  std::vector<double> RawSamples(const Properties& segment, const Group& lcd, const std::string& channel,
                                 const std::string& directory, std::size_t num_points) const;

  std::string source_;
  std::string path_;
  const ReaderOptions& options_;
  ZipArchive zip_;
  std::optional<Properties> shared_;
  mutable std::string buffer_;  // channel data, reused across channels
};

std::vector<double> JpkReader::RawSamples(const Properties& segment, const Group& lcd, const std::string& channel,
                                          const std::string& directory, std::size_t num_points) const {
  const std::string* file = FindProperty(segment, "channel." + channel + ".data.file.name");
  const std::string member = directory + (file != nullptr ? *file : "channels/" + channel + ".dat");
  const std::string* format = FindProperty(segment, "channel." + channel + ".data.file.format");
  if (format != nullptr && *format != "raw") {
    Fail("channel '" + channel + "' is stored as '" + *format + "'; only raw data files are supported");
  }
  zip_.ReadInto(member, buffer_);
  const std::string& data = buffer_;
  const std::string* type = lcd.Find("type");
  const std::string* encoder = lcd.Find("encoder.type");
  const std::string type_text = type != nullptr ? *type : "";
  const std::string encoder_text = encoder != nullptr ? *encoder : "";
  std::size_t width = 0;
  enum class Kind { kInt, kUInt, kFloat } kind = Kind::kInt;
  if (type_text == "float-data" || type_text == "float") {
    width = 4, kind = Kind::kFloat;
  } else if (type_text == "double-data" || type_text == "double") {
    width = 8, kind = Kind::kFloat;
  } else if (type_text == "integer-data" || type_text == "memory-integer-data") {
    width = 4, kind = encoder_text == "unsignedinteger" ? Kind::kUInt : Kind::kInt;
  } else if (type_text == "short-data" || type_text == "short" || type_text == "memory-short-data") {
    width = 2, kind = encoder_text == "unsignedshort" ? Kind::kUInt : Kind::kInt;
  } else {
    Fail("channel '" + channel + "' has data type '" + type_text +
         "'; supported: integer-data, short-data, float-data, double-data");
  }
  if (data.size() != width * num_points) {
    Fail("channel '" + channel + "' data file '" + member + "' has " + std::to_string(data.size()) +
         " bytes but the segment header says " + std::to_string(num_points) + " points of " +
         std::to_string(width) + " bytes; the file is inconsistent");
  }
  std::vector<double> values;
  values.reserve(num_points);
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  for (std::size_t i = 0; i < num_points; ++i, p += width) {
    double v = 0.0;
    if (width == 4) {
      v = kind == Kind::kFloat ? static_cast<double>(LoadValue<float>(p, ByteOrder::kBig))
          : kind == Kind::kInt ? static_cast<double>(LoadValue<std::int32_t>(p, ByteOrder::kBig))
                               : static_cast<double>(LoadValue<std::uint32_t>(p, ByteOrder::kBig));
    } else if (width == 2) {
      v = kind == Kind::kInt ? static_cast<double>(LoadValue<std::int16_t>(p, ByteOrder::kBig))
                             : static_cast<double>(LoadValue<std::uint16_t>(p, ByteOrder::kBig));
    } else {
      v = LoadValue<double>(p, ByteOrder::kBig);
    }
    values.push_back(v);
  }
  // Encoder: raw → base slot (absent for float data, which are stored in base units).
  if (lcd.Find("encoder.scaling.multiplier") != nullptr) {
    const Linear encoder_scaling = Scaling(lcd, "encoder.scaling.", "channel '" + channel + "' encoder");
    for (double& v : values) v = encoder_scaling.multiplier * v + encoder_scaling.offset;
  }
  return values;
}

SegmentKind KindFromStyle(const std::string& style) {
  if (style == "extend") return SegmentKind::kApproach;
  if (style == "retract") return SegmentKind::kRetract;
  if (style == "pause") return SegmentKind::kPause;
  return SegmentKind::kUnknown;
}

AfmCurve JpkReader::Read() {
  if (!zip_.Contains("header.properties")) {
    Fail("no header.properties in the archive; this is not a JPK force file");
  }
  const Properties header = ReadProperties("header.properties");
  if (zip_.Contains("shared-data/header.properties")) shared_ = ReadProperties("shared-data/header.properties");
  if (const std::string* type = FindProperty(header, "type"); type != nullptr && *type != "force-scan-series") {
    Fail("file type '" + *type + "' is not a single force curve (force-scan-series); force maps are not supported");
  }

  AfmCurve curve;
  AfmMetadata& meta = curve.metadata;
  meta.format = "jpk-force";
  meta.source_file = path_;
  meta.software = "JPK";
  meta.imaging_mode = "force-distance";
  const auto header_value = [&](const std::string& key) -> std::optional<std::string> {
    const std::string* v = FindProperty(header, "force-scan-series." + key);
    if (v == nullptr || Trim(*v).empty()) return std::nullopt;
    return std::string(Trim(*v));
  };
  meta.instrument = header_value("description.instrument");
  meta.software_version = header_value("description.source-software");
  if (const auto setpoint = header_value("header.force-settings.relative-setpoint")) {
    meta.setpoint = ParseDouble(*setpoint);
    meta.setpoint_unit = "V";  // relative setpoint on vDeflection, volts above the baseline
  } else if (const auto absolute = header_value("header.force-settings.setpoint")) {
    meta.setpoint = ParseDouble(*absolute);
    meta.setpoint_unit = "V";
  }

  // Segments: count from the header, else from the archive listing.
  std::size_t count = 0;
  if (const auto text = header_value("force-segments.count")) {
    const std::optional<double> value = ParseDouble(*text);
    if (!value || *value < 0) Fail("force-segments.count '" + *text + "' is not a count");
    count = static_cast<std::size_t>(*value);
  } else {
    while (zip_.Contains("segments/" + std::to_string(count) + "/segment-header.properties")) ++count;
  }
  if (count == 0) Fail("the file holds no force segments");

  double time_offset = 0.0;
  std::optional<double> sensitivity;
  std::optional<double> spring_constant;
  for (std::size_t s = 0; s < count; ++s) {
    const std::string directory = "segments/" + std::to_string(s) + "/";
    const Properties segment = ReadProperties(directory + "segment-header.properties");
    const auto seg_value = [&](const std::string& key) -> const std::string* {
      return FindProperty(segment, "force-segment-header." + key);
    };
    AfmSegment out;
    const std::string* style = seg_value("settings.style");
    out.kind = style != nullptr ? KindFromStyle(*style) : SegmentKind::kUnknown;
    const std::string* name = seg_value("name.name");
    out.name = name != nullptr ? *name : (style != nullptr ? *style : "segment " + std::to_string(s));
    const std::string* points_text = seg_value("num-points");
    const std::optional<double> points = points_text != nullptr ? ParseDouble(*points_text) : std::nullopt;
    if (!points || *points < 0) Fail("segment " + std::to_string(s) + " has no num-points; the file is incomplete");
    const auto n = static_cast<std::size_t>(*points);
    if (s == 0) {
      if (const std::string* stamp = seg_value("time-stamp"); stamp != nullptr && stamp->size() >= 19) {
        meta.date = stamp->substr(0, 10);
        meta.time = stamp->substr(11, 8);
      }
      if (const std::string* feedback = seg_value("settings.feedback-mode.name")) meta.feedback_mode = *feedback;
    }

    const std::string* list = FindProperty(segment, "channels.list");
    if (list == nullptr) Fail("segment " + std::to_string(s) + " lists no channels; the file is incomplete");
    bool have_deflection = false;
    for (const std::string_view channel_view : SplitFields(Trim(*list), ' ')) {
      const std::string channel(Trim(channel_view));
      if (channel.empty()) continue;
      const bool is_deflection = channel == "vDeflection";
      const bool is_height = channel == "height" || channel == "strainGaugeHeight";
      const bool is_measured = channel == "capacitiveSensorHeight" || channel == "measuredHeight";
      if (!is_deflection && !is_height && !is_measured) continue;
      const Group lcd = LcdGroup(segment, channel);
      std::vector<double> values = RawSamples(segment, lcd, channel, directory, n);
      std::vector<Linear> chain;
      if (is_deflection) {
        // volts → distance (sensitivity) → force (spring constant).
        if (options_.sensitivity_m_per_V) {
          const std::string* base = lcd.Find("conversion-set.conversions.base");
          if (base != nullptr && *base != "volts") {
            Fail("vDeflection base slot is '" + *base + "', not 'volts'; a sensitivity in m/V cannot be applied");
          }
          chain.push_back(Linear{*options_.sensitivity_m_per_V, 0.0});
          sensitivity = *options_.sensitivity_m_per_V;
        } else {
          try {
            ConversionChain(lcd, channel, "distance", 0, chain);
          } catch (const MissingSlot&) {
            FailGive("deflection sensitivity missing from the file (vDeflection has no 'distance' conversion)",
                     kSensitivityOption);
          }
          sensitivity = Number(lcd, "conversion-set.conversion.distance.scaling.multiplier", "sensitivity");
        }
        for (const Linear& step : chain) {
          for (double& v : values) v = step.multiplier * v + step.offset;
        }
        out.deflection_m = values;
        // distance → force: the force conversion's own step (its base slot must be distance).
        const std::string force_prefix = "conversion-set.conversion.force.";
        const std::string* defined = lcd.Find(force_prefix + "defined");
        double k = 0.0;
        if (options_.spring_constant_N_per_m) {
          k = *options_.spring_constant_N_per_m;
        } else {
          if (defined == nullptr || *defined != "true") {
            FailGive("spring constant missing from the file (vDeflection has no 'force' conversion)",
                     kSpringConstantOption);
          }
          const std::string* base = lcd.Find(force_prefix + "base-calibration-slot");
          if (base != nullptr && *base != "distance") {
            Fail("vDeflection 'force' conversion is based on slot '" + *base +
                 "', expected 'distance'; the file's conversion chain is not the usual volts → distance → force");
          }
          const Linear step = Scaling(lcd, force_prefix + "scaling.", "channel 'vDeflection' conversion 'force'");
          if (step.offset != 0.0) {
            Fail("vDeflection 'force' conversion has offset " + FormatNumber(step.offset) +
                 " N; force = spring constant × deflection needs offset 0");
          }
          k = step.multiplier;
        }
        if (!(k > 0.0) || !std::isfinite(k)) {
          FailGive("spring constant in the file (" + FormatNumber(k) + " N/m) is not positive", kSpringConstantOption);
        }
        if (spring_constant && *spring_constant != k) {
          FailGive("segments disagree on the spring constant (" + FormatNumber(*spring_constant) + " vs " +
                       FormatNumber(k) + " N/m)",
                   kSpringConstantOption);
        }
        spring_constant = k;
        out.force_N.resize(n);
        for (std::size_t i = 0; i < n; ++i) out.force_N[i] = k * out.deflection_m[i];
        have_deflection = true;
      } else {
        const std::string* default_slot = lcd.Find("conversion-set.conversions.default");
        const std::string slot = default_slot != nullptr ? *default_slot : "nominal";
        try {
          ConversionChain(lcd, channel, slot, 0, chain);
        } catch (const MissingSlot& missing) {
          Fail("channel '" + channel + "' default conversion '" + missing.slot + "' is not defined in the file");
        }
        for (const Linear& step : chain) {
          for (double& v : values) v = step.multiplier * v + step.offset;
        }
        (is_height ? out.height_piezo_m : out.height_measured_m) = std::move(values);
      }
    }
    if (!have_deflection) Fail("segment " + std::to_string(s) + " has no vDeflection channel");
    if (out.height_piezo_m.empty() && out.height_measured_m.empty()) {
      Fail("segment " + std::to_string(s) + " has no height channel (height, capacitiveSensorHeight)");
    }
    // Time: uniform sampling over the segment duration, segments back to back.
    const std::string* duration_text = seg_value("duration");
    const std::optional<double> duration = duration_text != nullptr ? ParseDouble(*duration_text) : std::nullopt;
    if (duration && *duration > 0.0 && n > 0) {
      out.time_s.resize(n);
      const double dt = *duration / static_cast<double>(n);
      for (std::size_t i = 0; i < n; ++i) out.time_s[i] = time_offset + dt * static_cast<double>(i);
      time_offset += *duration;
    }
    curve.segments.push_back(std::move(out));
  }
  meta.spring_constant_N_per_m = spring_constant;
  meta.sensitivity_m_per_V = sensitivity;
  meta.spring_constant_from_user = options_.spring_constant_N_per_m.has_value();
  meta.sensitivity_from_user = options_.sensitivity_m_per_V.has_value();
  ComputeTipPosition(curve);
  return reader_detail::FinishCurve(std::move(curve));
}

}  // namespace

AfmCurve ParseJpkForce(std::string_view bytes, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  JpkReader reader(bytes, source_path, options);
  return reader.Read();
}

}  // namespace nanoteleop::identification
