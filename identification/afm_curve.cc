#include "identification/afm_curve.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/validation.h"

namespace nanoteleop::identification {

AfmDataError::AfmDataError(const std::string& what)
    : common::ValidationError(what), message_(OptionMessage().Text(what)) {}

AfmDataError::AfmDataError(OptionMessage message)
    : common::ValidationError(message.Plain()), message_(std::move(message)) {}

void ThrowAfmDataError(std::string_view source, const OptionMessage& message) {
  throw AfmDataError(OptionMessage().Text(source).Text(": ").Append(message));
}

void ThrowAfmDataError(std::string_view source, std::string_view message) {
  std::string text;
  text.reserve(source.size() + message.size() + 2);
  text.append(source).append(": ").append(message);
  throw AfmDataError(text);
}

std::string_view SegmentKindName(SegmentKind kind) noexcept {
  switch (kind) {
    case SegmentKind::kApproach: return "approach";
    case SegmentKind::kRetract: return "retract";
    case SegmentKind::kPause: return "pause";
    case SegmentKind::kUnknown: break;
  }
  return "unknown";
}

std::string_view AfmChannelName(AfmChannel channel) noexcept {
  switch (channel) {
    case AfmChannel::kTime: return "time";
    case AfmChannel::kHeightPiezo: return "height (piezo)";
    case AfmChannel::kHeightMeasured: return "height (measured)";
    case AfmChannel::kDeflection: return "deflection";
    case AfmChannel::kForce: return "force";
    case AfmChannel::kTipPosition: break;
  }
  return "tip position";
}

const std::vector<double>& AfmSegment::Channel(AfmChannel channel) const {
  switch (channel) {
    case AfmChannel::kTime: return time_s;
    case AfmChannel::kHeightPiezo: return height_piezo_m;
    case AfmChannel::kHeightMeasured: return height_measured_m;
    case AfmChannel::kDeflection: return deflection_m;
    case AfmChannel::kForce: return force_N;
    case AfmChannel::kTipPosition: break;
  }
  return tip_position_m;
}

std::size_t AfmCurve::num_points() const {
  std::size_t n = 0;
  for (const AfmSegment& segment : segments) n += segment.size();
  return n;
}

const AfmSegment* AfmCurve::FindSegment(SegmentKind kind) const {
  for (const AfmSegment& segment : segments) {
    if (segment.kind == kind) return &segment;
  }
  return nullptr;
}

std::string FileNameOf(std::string_view path) {
  const std::size_t slash = path.find_last_of('/');
  return std::string(slash == std::string_view::npos ? path : path.substr(slash + 1));
}

std::string AfmCurve::SourceName() const {
  return metadata.source_file.empty() ? std::string("<memory>") : FileNameOf(metadata.source_file);
}

void AfmCurve::ValidateOrThrow(std::size_t min_points) const {
  const std::string source = SourceName();
  if (segments.empty()) ThrowAfmDataError(source, "the curve has no segments; the file holds no force data");
  constexpr AfmChannel kAll[] = {AfmChannel::kTime,       AfmChannel::kHeightPiezo, AfmChannel::kHeightMeasured,
                                 AfmChannel::kDeflection, AfmChannel::kForce,       AfmChannel::kTipPosition};
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const AfmSegment& segment = segments[s];
    const std::string where = "segment " + std::to_string(s) + " (" + std::string(SegmentKindName(segment.kind)) +
                              ")";
    const std::size_t n = segment.size();
    if (n < min_points) {
      ThrowAfmDataError(source, where + " has " + std::to_string(n) + " points; at least " +
                                    std::to_string(min_points) + " are needed");
    }
    if (segment.deflection_m.empty() || segment.tip_position_m.empty()) {
      ThrowAfmDataError(source, where + " lacks deflection or tip position; the reader must supply force, "
                                        "deflection and tip position");
    }
    if (segment.height_piezo_m.empty() && segment.height_measured_m.empty()) {
      ThrowAfmDataError(source, where + " has no height channel; map a height column");
    }
    for (const AfmChannel channel : kAll) {
      const std::vector<double>& values = segment.Channel(channel);
      if (values.empty()) continue;
      if (values.size() != n) {
        ThrowAfmDataError(source, where + ": channel '" + std::string(AfmChannelName(channel)) + "' has " +
                                      std::to_string(values.size()) + " points but 'force' has " +
                                      std::to_string(n) + "; all channels must have the same length");
      }
      if (common::AllFinite(values)) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(values[i])) {
          ThrowAfmDataError(source, where + ": channel '" + std::string(AfmChannelName(channel)) +
                                        "' has a non-finite value (" + std::to_string(values[i]) + ") at index " +
                                        std::to_string(i) + "; channels must be finite");
        }
      }
    }
  }
}

std::vector<double> ConcatenateChannel(const AfmCurve& curve, AfmChannel channel) {
  std::vector<double> result;
  result.reserve(curve.num_points());
  for (const AfmSegment& segment : curve.segments) {
    const std::vector<double>& values = segment.Channel(channel);
    if (values.size() != segment.size()) {
      ThrowAfmDataError(curve.SourceName(), "segment '" + segment.name + "' has no channel '" +
                                                std::string(AfmChannelName(channel)) + "'");
    }
    result.insert(result.end(), values.begin(), values.end());
  }
  return result;
}

void ComputeTipPosition(AfmCurve& curve) {
  for (AfmSegment& segment : curve.segments) {
    const std::vector<double>& height = segment.height_m();
    segment.tip_position_m.resize(height.size());
    for (std::size_t i = 0; i < height.size() && i < segment.deflection_m.size(); ++i) {
      segment.tip_position_m[i] = height[i] + segment.deflection_m[i];
    }
  }
}

}  // namespace nanoteleop::identification
