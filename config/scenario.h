#pragma once
/// Scenario files: one YAML file describes a whole experiment; `--set key=value` overrides single keys.
///
/// Every key the loader accepts is declared once in a `KeySpec` (scenario_schema.cc), with its kind, its
/// dimension, its default and its documentation; docs/scenario.md is checked against that list by a test.
/// Values are written as users think of them — `radius: 20 nm`, `relative_humidity: 40 %` — and refused, with
///
///     file:line: key.path: value: rule
///
/// when a key is unknown, a unit is missing, a dimension is wrong or a value is out of range. `--set` overrides
/// report `--set` in place of `file:line`.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "common/quantity.h"

namespace nanoteleop::config {

/// Thrown for any scenario problem; the message is one complete line.
class ScenarioError : public common::ValidationError {
 public:
  using common::ValidationError::ValidationError;
};

enum class ValueKind { kQuantity, kBoolean, kChoice, kInteger, kText };

/// Range rules checked at load, so the message can point at the file line.
enum class ValueRule {
  kAny,
  kPositive,          ///< > 0
  kNonNegative,       ///< >= 0
  kUnitInterval,      ///< [0, 1]
  kOpenUnitInterval,  ///< (0, 1)
  kAcuteAngle,        ///< [0, 90°)
  kOpenRightAngle,    ///< (0, 90°)
  kPoissonRatio,      ///< (-1, 0.5]
};

struct KeySpec {
  std::string key;  ///< dotted path, e.g. "tip.radius"
  ValueKind kind = ValueKind::kQuantity;
  common::Dimension dimension{};  ///< for kQuantity
  ValueRule rule = ValueRule::kAny;
  std::string default_value;  ///< as a user would write it; "auto" = derived (documented in `doc`)
  bool auto_allowed = false;  ///< whether "auto" is a legal value
  std::vector<std::string> choices;  ///< for kChoice
  std::string doc;                   ///< one sentence for docs/scenario.md and --help
  /// A text naming a file: a relative path other than the default, given in a scenario file, is made absolute
  /// against that file's directory as it is loaded (so scenario.resolved.yaml names the same file from anywhere).
  bool file_path = false;
};

/// Where a value came from: "file.yaml:12", "--set", or "default".
struct ValueSource {
  std::string origin;

  std::string Prefix() const { return origin; }
};

/// A loaded scenario: every schema key has a value (given or default), each with its source.
class Scenario {
 public:
  /// Starts with every key at its default.
  explicit Scenario(const std::vector<KeySpec>& schema);

  /// Loads a YAML file over the current values. Throws ScenarioError.
  void LoadYamlFile(const std::string& path);
  /// Loads YAML text; `source_name` stands in for the file name in messages.
  void LoadYamlText(std::string_view text, std::string_view source_name);
  /// Applies "key=value". Throws ScenarioError naming `--set`.
  void ApplySet(std::string_view assignment);

  /// Typed access (SI for quantities). Asking for a key not in the schema or of another kind is a programming
  /// error and throws std::logic_error.
  double GetQuantity(std::string_view key) const;
  /// nullopt when the value is "auto".
  std::optional<double> GetQuantityOrAuto(std::string_view key) const;
  bool GetBoolean(std::string_view key) const;
  const std::string& GetChoice(std::string_view key) const;
  long GetInteger(std::string_view key) const;
  const std::string& GetText(std::string_view key) const;
  /// The value as written (or the default text).
  const std::string& GetRawText(std::string_view key) const;
  bool IsDefault(std::string_view key) const;
  const ValueSource& Source(std::string_view key) const;

  /// Throws ScenarioError "source: key: value: rule" — for cross-field rules found after loading.
  [[noreturn]] void Fail(std::string_view key, std::string_view rule) const;

  /// The scenario as nested YAML with every value (given or default), in schema order. Re-loading it gives the
  /// same scenario. `notes` (key → text) are written as end-of-line comments, e.g. the number an `auto` value
  /// resolved to: `stiffness: auto  # = 0.2 N/m`; keys not in the schema are ignored.
  std::string ToYaml(const std::map<std::string, std::string>& notes = {}) const;

  const std::vector<KeySpec>& schema() const { return *schema_; }

  /// Use tracking, for refusing keys an experiment ignores (runner/runner.h). Every typed getter marks its key as
  /// read (GetRawText, IsDefault and Source do not: they describe a value without using it). The marks are
  /// bookkeeping of a const object, so two threads must not read one Scenario at once (each run copies its own).
  void ForgetReads() const noexcept;
  /// The keys given a value other than their schema default's text (in a file or by --set) that no typed getter
  /// has read since construction or ForgetReads, in schema order. A scenario.resolved.yaml writes every key, the
  /// untouched ones with their default text, so re-loading it does not make them count as given.
  std::vector<std::string> GivenKeysNotRead() const;
  /// The keys a typed getter has read since construction or ForgetReads, in schema order.
  std::vector<std::string> ReadKeys() const;
  /// Marks as read every key that `copy` (a copy of this scenario, e.g. one cell of a grid) has read and still holds
  /// with this scenario's text and source: an experiment that builds its runs from copies uses the keys it reads
  /// there. A key the copy was given another value for (the cell's own controller, scale, duration) stays unread
  /// here, so a value given for it still counts as unused.
  void AdoptReadsOf(const Scenario& copy) const noexcept;

 private:
  struct Entry {
    const KeySpec* spec = nullptr;
    std::string text;
    ValueSource source{"default"};
    bool is_default = true;
    double number = 0.0;  // quantity (SI) or integer
    bool is_auto = false;
    bool boolean = false;
    mutable bool read = false;  // marked by Find (see ForgetReads)
  };

  void Assign(std::string_view key, std::string_view text, const ValueSource& source);
  // Makes the relative file_path values that `scenario_path` gave absolute (KeySpec::file_path).
  void ResolveFilePaths(const std::string& scenario_path);
  const Entry& Find(std::string_view key, ValueKind kind) const;
  static void Parse(Entry& entry, std::string_view text, const ValueSource& source);

  const std::vector<KeySpec>* schema_;
  std::map<std::string, Entry, std::less<>> entries_;
};

/// Closest schema key to `key` by edit distance, for "did you mean" hints; empty if nothing is close.
std::string SuggestKey(const std::vector<KeySpec>& schema, std::string_view key);

}  // namespace nanoteleop::config
