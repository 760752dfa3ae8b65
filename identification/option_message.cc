// Option messages and the refusal that carries one (option_message.h).
#include "identification/option_message.h"

#include <utility>

namespace nanoteleop::identification {

OptionMessage& OptionMessage::Text(std::string_view text) {
  pieces_.push_back(Piece{std::string(text), false});
  return *this;
}

OptionMessage& OptionMessage::Field(std::string_view qualified_member) {
  pieces_.push_back(Piece{std::string(qualified_member), true});
  return *this;
}

OptionMessage& OptionMessage::Append(const OptionMessage& other) {
  pieces_.insert(pieces_.end(), other.pieces_.begin(), other.pieces_.end());
  return *this;
}

std::string OptionMessage::Render(const std::function<std::string(const std::string& field)>& name_of) const {
  std::string out;
  for (const Piece& piece : pieces_) out += piece.is_field ? name_of(piece.text) : piece.text;
  return out;
}

std::string OptionMessage::Plain() const {
  return Render([](const std::string& field) { return field; });
}

OptionError::OptionError(OptionMessage message)
    : common::ValidationError(message.Plain()), message_(std::move(message)) {}

}  // namespace nanoteleop::identification
