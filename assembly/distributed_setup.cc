#include "assembly/distributed_setup.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>

#include "common/quantity.h"

namespace nanoteleop::assembly {

namespace {

constexpr long kMaxDomainId = 232;  // the DDS domain range every vendor (and ROS 2) accepts with default ports
constexpr std::size_t kMaxPartitionLength = 64;
constexpr double kMaxWait_s = 3600.0;

bool PartitionCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '-' || c == '/';
}

// Keys only one process reads for itself: the master alone writes the log and drives the device under the hand.
bool LocalToOneSide(std::string_view key) { return key.starts_with("logging.") || key.starts_with("device."); }

// "key: value" lines → key → value.
std::map<std::string, std::string, std::less<>> ParseExchangeText(std::string_view text) {
  std::map<std::string, std::string, std::less<>> values;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = text.substr(0, end);
    const std::size_t colon = line.find(": ");
    if (colon != std::string_view::npos) values.emplace(line.substr(0, colon), line.substr(colon + 2));
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return values;
}

// "file 1234 bytes, FNV-1a 64 0123456789abcdef": what a file compares by, so two hosts that keep the same file under
// different paths agree; empty when it cannot be read (it is then compared as written; its builder refuses it).
std::string FileContentKey(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return "";
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a 64 (Fowler, Noll, Vo): offset basis and prime
  std::uint64_t size = 0;
  char buffer[65536];
  while (file.read(buffer, sizeof buffer) || file.gcount() > 0) {
    for (std::streamsize i = 0; i < file.gcount(); ++i) {
      hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
    }
    size += static_cast<std::uint64_t>(file.gcount());
  }
  if (file.bad()) return "";
  char text[64];
  std::snprintf(text, sizeof text, "file %llu bytes, FNV-1a 64 %016llx", static_cast<unsigned long long>(size),
                static_cast<unsigned long long>(hash));
  return text;
}

// The value a key compares by: a quantity's SI value to the last bit ("20 nm" and "0.02 um" agree), a file by its
// content (another path to the same bytes agrees), any other value as written. Resolving does not count as reading
// the key (GetRawText), so the unused-key check is unchanged.
std::string ComparedValue(const config::KeySpec& spec, const std::string& raw) {
  if (spec.file_path && raw != spec.default_value) {
    const std::string content = FileContentKey(raw);
    return content.empty() ? raw : content;
  }
  if (spec.kind != config::ValueKind::kQuantity || raw == "auto") return raw;
  try {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", common::ParseQuantityAs(raw, spec.dimension, spec.key));
    return text;
  } catch (const common::QuantityError&) {
    return raw;  // not a single quantity (validated by its builder): compared as written
  }
}

}  // namespace

DistributedSetup BuildDistributedSetup(const config::Scenario& scenario) {
  DistributedSetup setup;
  const long domain = scenario.GetInteger("dds.domain_id");
  if (domain > kMaxDomainId) scenario.Fail("dds.domain_id", "must be <= 232 (the DDS and ROS 2 domain range)");
  setup.domain_id = static_cast<std::uint32_t>(domain);
  setup.partition = scenario.GetText("dds.partition");
  if (setup.partition.empty() || setup.partition.size() > kMaxPartitionLength) {
    scenario.Fail("dds.partition", "must have 1 to 64 characters");
  }
  if (!std::all_of(setup.partition.begin(), setup.partition.end(), PartitionCharacter)) {
    scenario.Fail("dds.partition", "may hold only letters, digits and . _ - / (no DDS partition wildcards * ? [)");
  }
  setup.discovery_timeout_s = scenario.GetQuantity("dds.discovery_timeout");
  setup.lockstep_timeout_s = scenario.GetQuantity("dds.lockstep_timeout");
  for (const auto& [key, value] : {std::pair{"dds.discovery_timeout", setup.discovery_timeout_s},
                                   std::pair{"dds.lockstep_timeout", setup.lockstep_timeout_s}}) {
    if (!(value <= kMaxWait_s)) scenario.Fail(key, "must be <= 1 h (a wait longer than that is a hung process)");
  }
  return setup;
}

std::string ScenarioExchangeText(const config::Scenario& scenario) {
  std::string text;
  for (const config::KeySpec& spec : scenario.schema()) {
    if (LocalToOneSide(spec.key)) continue;
    const std::string& raw = scenario.GetRawText(spec.key);
    text += spec.key;
    text += ": ";
    text += ComparedValue(spec, raw);
    text += '\t';
    text += raw;
    text += '\n';
  }
  return text;
}

std::vector<std::string> DifferingScenarioKeys(std::string_view local, std::string_view peer) {
  const auto mine = ParseExchangeText(local);
  const auto theirs = ParseExchangeText(peer);
  std::vector<std::string> differing;
  const auto describe = [](const auto& values, const std::string& key) {
    const auto it = values.find(key);
    if (it == values.end()) return std::string("(absent)");
    const std::size_t tab = it->second.find('\t');
    return "'" + (tab == std::string::npos ? it->second : it->second.substr(tab + 1)) + "'";
  };
  const auto compared = [](const std::string& value) { return value.substr(0, value.find('\t')); };
  std::vector<std::string> keys;
  for (const auto& [key, value] : mine) keys.push_back(key);
  for (const auto& [key, value] : theirs) {
    if (!mine.contains(key)) keys.push_back(key);
  }
  for (const std::string& key : keys) {
    const auto a = mine.find(key);
    const auto b = theirs.find(key);
    if (a != mine.end() && b != theirs.end() && compared(a->second) == compared(b->second)) continue;
    differing.push_back(key + ": " + describe(mine, key) + " here, " + describe(theirs, key) + " at the peer");
  }
  return differing;
}

}  // namespace nanoteleop::assembly
