#pragma once
/// Messages that name options by their library names (OptionMessage), and the refusal that carries one
/// (OptionError). The identification library names the option struct's member ("IdentifyOptions.tip_radius_m");
/// `nanoteleop identify` renders the same message with its flags (apps/identify_command.cc, FlagOf).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace nanoteleop::identification {

/// A message that names options: literal text and option fields in reading order. A field is an option struct's
/// member by its qualified name ("SeriesIdentifyOptions.tau_min_s", "ReaderOptions.spring_constant_N_per_m"), so
/// a front end can put its own name for it (a command-line flag) in its place; the library itself never names a
/// front end's flag.
class OptionMessage {
 public:
  OptionMessage& Text(std::string_view text);
  OptionMessage& Field(std::string_view qualified_member);
  OptionMessage& Append(const OptionMessage& other);
  /// The message with every field replaced by `name_of(field)`.
  std::string Render(const std::function<std::string(const std::string& field)>& name_of) const;
  /// The message with the fields by their qualified member names.
  std::string Plain() const;

 private:
  struct Piece {
    std::string text;
    bool is_field = false;
  };
  std::vector<Piece> pieces_;
};

/// A refusal that names options: an option value breaking its rule, a missing option the model needs, or data
/// refused under the options given. what() is message().Plain(). (Refused AFM data that names an option is an
/// AfmDataError carrying its OptionMessage, afm_curve.h.)
class OptionError : public common::ValidationError {
 public:
  explicit OptionError(OptionMessage message);
  const OptionMessage& message() const { return message_; }

 private:
  OptionMessage message_;
};

}  // namespace nanoteleop::identification
