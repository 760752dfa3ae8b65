#pragma once
/// The one exception family of nanoteleop's libraries (docs/conventions.md, "Errors"). Every library throws a
/// kind derived from common::Error, whose what() is one complete, user-facing line; the CLI catches common::Error,
/// prints it and exits non-zero. std::logic_error stays for programming errors (a key read as the wrong kind),
/// which no caller handles.
///
///     common::Error                  anything the user can act on
///     ├── common::ValidationError    a value, key, option or file content breaks a rule
///     │   ├── common::QuantityError         a quantity's grammar, unit or dimension (common/quantity.h)
///     │   ├── config::ScenarioError         a scenario file, --set or scenario-derived option
///     │   └── identification::AfmDataError  unreadable, inconsistent or unusable AFM data
///     └── common::IoError            a file or directory cannot be opened, written, created or moved

#include <stdexcept>

namespace nanoteleop::common {

/// Base of every library exception: one user-facing line. Thrown as itself for failures that are neither bad
/// input nor I/O (a solver that cannot be set up, a run that fails for a reason the message names).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value, key, option or file content breaks a rule. Configuration messages read
/// `<struct>.<field> (<value> <unit>) must be <rule>` (common::Validator); others name the key or field, the value
/// and the rule the same way.
class ValidationError : public Error {
 public:
  using Error::Error;
};

/// A file or directory cannot be opened, read, written, created or moved into place; the message names the path.
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace nanoteleop::common
