#include "config/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/physical_constants.h"
#include "common/text.h"
#include "common/validation.h"

namespace nanoteleop::config {
namespace {

std::string Join(const std::vector<std::string>& items, std::string_view separator) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) text.append(separator);
    text.append(items[i]);
  }
  return text;
}

// A message stays one readable line: a value longer than this is quoted by its start and its length.
constexpr std::size_t kMaxQuotedValueBytes = 120;

std::string QuotedValue(std::string_view value) {
  if (value.empty()) return "(empty)";
  if (value.size() <= kMaxQuotedValueBytes) return std::string(value);
  std::size_t cut = kMaxQuotedValueBytes - 20;
  while (cut > 0 && (static_cast<unsigned char>(value[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
  return std::string(value.substr(0, cut)) + "… (" + std::to_string(value.size()) + " characters)";
}

[[noreturn]] void Throw(const ValueSource& source, std::string_view key, std::string_view value,
                        std::string_view rule) {
  std::string message = source.origin;
  message.append(": ").append(key).append(": ").append(QuotedValue(value)).append(": ");
  message.append(rule);
  throw ScenarioError(message);
}

std::string Lower(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string RuleText(ValueRule rule, const common::Dimension& dimension) {
  const std::string unit = common::SiUnitSymbol(dimension);
  switch (rule) {
    case ValueRule::kAny: return "";
    case ValueRule::kPositive: return "must be > 0";
    case ValueRule::kNonNegative: return "must be >= 0";
    case ValueRule::kUnitInterval: return "must be in [0, 1] (0 % to 100 %)";
    case ValueRule::kOpenUnitInterval: return "must be in (0, 1) (strictly between 0 % and 100 %)";
    case ValueRule::kAcuteAngle: return "must be in [0 deg, 90 deg)";
    case ValueRule::kOpenRightAngle: return "must be in (0 deg, 90 deg)";
    case ValueRule::kPoissonRatio: return "must be in (-1, 0.5]";
  }
  return "";
}

bool Satisfies(ValueRule rule, double value) {
  constexpr double kRightAngle = common::kPi / 2;
  switch (rule) {
    case ValueRule::kAny: return true;
    case ValueRule::kPositive: return value > 0;
    case ValueRule::kNonNegative: return value >= 0;
    case ValueRule::kUnitInterval: return value >= 0 && value <= 1;
    case ValueRule::kOpenUnitInterval: return value > 0 && value < 1;
    case ValueRule::kAcuteAngle: return value >= 0 && value < kRightAngle;
    case ValueRule::kOpenRightAngle: return value > 0 && value < kRightAngle;
    case ValueRule::kPoissonRatio: return value > -1 && value <= 0.5;
  }
  return false;
}

void Flatten(const YAML::Node& node, const std::string& prefix, const std::string& source_name,
             std::vector<std::tuple<std::string, std::string, ValueSource>>& out) {
  std::set<std::string> seen;
  for (const auto& item : node) {
    const std::string name = item.first.as<std::string>();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const ValueSource source{source_name + ":" + std::to_string(item.first.Mark().line + 1)};
    if (!seen.insert(name).second) Throw(source, key, "", "duplicate key");
    const YAML::Node& value = item.second;
    if (value.IsMap()) {
      Flatten(value, key, source_name, out);
    } else if (value.IsScalar()) {
      out.emplace_back(key, value.Scalar(), source);
    } else if (value.IsNull()) {
      Throw(source, key, "", "has no value");
    } else {
      Throw(source, key, "(list)", "must be a single value, not a list");
    }
  }
}

}  // namespace

std::string SuggestKey(const std::vector<KeySpec>& schema, std::string_view key) {
  std::string best;
  std::size_t best_distance = 4;  // more than 3 edits away is no longer a typo
  for (const auto& spec : schema) {
    const std::size_t distance = EditDistance(spec.key, key);
    if (distance < best_distance) {
      best_distance = distance;
      best = spec.key;
    }
  }
  return best;
}

Scenario::Scenario(const std::vector<KeySpec>& schema) : schema_(&schema) {
  for (const auto& spec : schema) {
    Entry entry;
    entry.spec = &spec;
    Parse(entry, spec.default_value, ValueSource{"default"});
    entry.is_default = true;
    entries_.emplace(spec.key, std::move(entry));
  }
}

void Scenario::Parse(Entry& entry, std::string_view text, const ValueSource& source) {
  const KeySpec& spec = *entry.spec;
  entry.text = std::string(text);
  entry.source = source;
  entry.is_default = false;
  entry.is_auto = false;
  if (spec.auto_allowed && Lower(text) == "auto") {
    entry.is_auto = true;
    return;
  }
  switch (spec.kind) {
    case ValueKind::kQuantity: {
      common::Quantity quantity;
      try {
        quantity = common::ParseQuantity(text);
      } catch (const common::QuantityError& error) {
        Throw(source, spec.key, text, error.what());
      }
      const std::string mismatch = common::DimensionMismatch(quantity, spec.dimension);
      if (!mismatch.empty()) Throw(source, spec.key, text, mismatch);
      if (!Satisfies(spec.rule, quantity.value)) Throw(source, spec.key, text, RuleText(spec.rule, spec.dimension));
      entry.number = quantity.value;
      return;
    }
    case ValueKind::kBoolean: {
      const std::string lower = Lower(text);
      if (lower == "true" || lower == "yes" || lower == "on") {
        entry.boolean = true;
      } else if (lower == "false" || lower == "no" || lower == "off") {
        entry.boolean = false;
      } else {
        Throw(source, spec.key, text, "must be true or false");
      }
      return;
    }
    case ValueKind::kChoice: {
      if (std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
        Throw(source, spec.key, text, "must be one of " + Join(spec.choices, ", "));
      }
      return;
    }
    case ValueKind::kInteger: {
      const std::optional<long> value = common::ParseInteger(text);
      if (!value) Throw(source, spec.key, text, "must be an integer");
      if (!Satisfies(spec.rule, static_cast<double>(*value))) {
        Throw(source, spec.key, text, RuleText(spec.rule, spec.dimension));
      }
      entry.number = static_cast<double>(*value);
      return;
    }
    case ValueKind::kText:
      return;
  }
}

void Scenario::Assign(std::string_view key, std::string_view text, const ValueSource& source) {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    const std::string suggestion = SuggestKey(*schema_, key);
    Throw(source, key, text, suggestion.empty() ? "unknown key" : "unknown key (did you mean " + suggestion + "?)");
  }
  Parse(it->second, text, source);
}

void Scenario::LoadYamlText(std::string_view text, std::string_view source_name) {
  YAML::Node root;
  const std::string name(source_name);
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& error) {
    throw ScenarioError(name + ":" + std::to_string(error.mark.line + 1) + ": YAML syntax error: " + error.msg);
  }
  if (root.IsNull()) return;  // an empty file is the default scenario
  if (!root.IsMap()) {
    throw ScenarioError(name + ":" + std::to_string(root.Mark().line + 1) +
                        ": (top level): must be a mapping of keys such as 'tip:' and 'interaction:'");
  }
  std::vector<std::tuple<std::string, std::string, ValueSource>> values;
  try {
    Flatten(root, "", name, values);
  } catch (const YAML::Exception& error) {
    throw ScenarioError(name + ":" + std::to_string(error.mark.line + 1) + ": YAML error: " + error.msg);
  }
  for (const auto& [key, value, source] : values) Assign(key, value, source);
}

void Scenario::ResolveFilePaths(const std::string& scenario_path) {
  for (auto& [key, entry] : entries_) {
    if (!entry.spec->file_path || entry.is_default || entry.text == entry.spec->default_value) continue;
    const std::string_view origin = entry.source.origin;
    if (origin.substr(0, origin.rfind(':')) != scenario_path) continue;  // given by --set or another file
    const std::filesystem::path path(entry.text);
    if (path.is_absolute()) continue;
    entry.text = std::filesystem::absolute(std::filesystem::path(scenario_path).parent_path() / path)
                     .lexically_normal()
                     .string();
  }
}

void Scenario::LoadYamlFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ScenarioError(path + ": cannot open scenario file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  LoadYamlText(buffer.str(), path);
  ResolveFilePaths(path);
}

void Scenario::ApplySet(std::string_view assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw ScenarioError("--set: " + std::string(assignment) + ": must be key=value, e.g. tip.radius=\"20 nm\"");
  }
  auto trim = [](std::string_view s) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    return s;
  };
  Assign(trim(assignment.substr(0, equals)), trim(assignment.substr(equals + 1)), ValueSource{"--set"});
}

const Scenario::Entry& Scenario::Find(std::string_view key, ValueKind kind) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("scenario key not in schema: " + std::string(key));
  if (it->second.spec->kind != kind) throw std::logic_error("scenario key read as the wrong kind: " + std::string(key));
  it->second.read = true;
  return it->second;
}

void Scenario::ForgetReads() const noexcept {
  for (const auto& [key, entry] : entries_) entry.read = false;
}

std::vector<std::string> Scenario::ReadKeys() const {
  std::vector<std::string> keys;
  for (const KeySpec& spec : *schema_) {
    if (entries_.find(spec.key)->second.read) keys.push_back(spec.key);
  }
  return keys;
}

void Scenario::AdoptReadsOf(const Scenario& copy) const noexcept {
  for (const auto& [key, entry] : entries_) {
    const auto other = copy.entries_.find(key);
    if (other == copy.entries_.end() || !other->second.read) continue;
    if (other->second.text == entry.text && other->second.source.origin == entry.source.origin) entry.read = true;
  }
}

std::vector<std::string> Scenario::GivenKeysNotRead() const {
  std::vector<std::string> keys;
  for (const KeySpec& spec : *schema_) {
    const Entry& entry = entries_.find(spec.key)->second;
    if (!entry.read && !entry.is_default && entry.text != spec.default_value) keys.push_back(spec.key);
  }
  return keys;
}

double Scenario::GetQuantity(std::string_view key) const {
  const Entry& entry = Find(key, ValueKind::kQuantity);
  if (entry.is_auto) throw std::logic_error("scenario key is auto; use GetQuantityOrAuto: " + std::string(key));
  return entry.number;
}

std::optional<double> Scenario::GetQuantityOrAuto(std::string_view key) const {
  const Entry& entry = Find(key, ValueKind::kQuantity);
  if (entry.is_auto) return std::nullopt;
  return entry.number;
}

bool Scenario::GetBoolean(std::string_view key) const { return Find(key, ValueKind::kBoolean).boolean; }

const std::string& Scenario::GetChoice(std::string_view key) const { return Find(key, ValueKind::kChoice).text; }

long Scenario::GetInteger(std::string_view key) const {
  return static_cast<long>(Find(key, ValueKind::kInteger).number);
}

const std::string& Scenario::GetText(std::string_view key) const { return Find(key, ValueKind::kText).text; }

const std::string& Scenario::GetRawText(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("scenario key not in schema: " + std::string(key));
  return it->second.text;
}

bool Scenario::IsDefault(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("scenario key not in schema: " + std::string(key));
  return it->second.is_default;
}

const ValueSource& Scenario::Source(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("scenario key not in schema: " + std::string(key));
  return it->second.source;
}

void Scenario::Fail(std::string_view key, std::string_view rule) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("scenario key not in schema: " + std::string(key));
  Throw(it->second.source, key, it->second.text, rule);
}

std::string Scenario::ToYaml(const std::map<std::string, std::string>& notes) const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  std::vector<std::string> open;  // path components of the maps currently open
  for (const auto& spec : *schema_) {
    std::vector<std::string> parts;
    std::stringstream stream(spec.key);
    for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
    std::size_t common_depth = 0;
    while (common_depth < open.size() && common_depth + 1 < parts.size() && open[common_depth] == parts[common_depth]) {
      ++common_depth;
    }
    while (open.size() > common_depth) {
      out << YAML::EndMap;
      open.pop_back();
    }
    for (std::size_t i = common_depth; i + 1 < parts.size(); ++i) {
      out << YAML::Key << parts[i] << YAML::Value << YAML::BeginMap;
      open.push_back(parts[i]);
    }
    out << YAML::Key << parts.back() << YAML::Value << entries_.at(spec.key).text;
    if (const auto note = notes.find(spec.key); note != notes.end()) out << YAML::Comment(note->second);
  }
  while (!open.empty()) {
    out << YAML::EndMap;
    open.pop_back();
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace nanoteleop::config
