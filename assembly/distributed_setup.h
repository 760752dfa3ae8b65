#pragma once
/// Scenario → what the master and slave processes of a distributed session agree on (docs/distributed.md):
/// the DDS domain and partition, the waits, and the scenario text they exchange and compare.
///
///   domain_id ← dds.domain_id (0–232, the ROS_DOMAIN_ID range); partition ← dds.partition (letters, digits and
///   . _ - / only, 1–64 characters); discovery_timeout_s ← dds.discovery_timeout; lockstep_timeout_s ←
///   dds.lockstep_timeout (both at most 1 h).
///
/// Scenario exchange: each side sends `ScenarioExchangeText` of the scenario it runs (one "key: compared<TAB>written"
/// line per key of the schema, in schema order: a quantity compares by its SI value to the last bit, so "20 nm" and
/// "0.02 um" agree; a file-valued key (operator.input) by the file's size and FNV-1a 64 hash, so two hosts that keep
/// the same file under different paths agree (as written when the file cannot be read); every other value, and
/// `auto`, as written) and refuses to start when
/// `DifferingScenarioKeys` of its own and the peer's is not empty. The keys only one side reads for itself
/// (`logging.*`: only the master writes the log; `device.*`: only the master drives the device under the hand) are
/// left out, so a slave started with other logging or device settings still joins.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "config/scenario.h"

namespace nanoteleop::assembly {

struct DistributedSetup {
  std::uint32_t domain_id = 0;       ///< DDS domain, 0–232
  std::string partition = "nanoteleop";
  double discovery_timeout_s = 10.0;  ///< s, > 0
  double lockstep_timeout_s = 5.0;    ///< s, > 0
};

/// Throws config::ScenarioError naming the key, the value and the rule
/// ("dds.domain_id (300) must be <= 232 (the DDS/ROS 2 domain range)").
DistributedSetup BuildDistributedSetup(const config::Scenario& scenario);

/// The scenario as the peers compare it (see the file comment).
std::string ScenarioExchangeText(const config::Scenario& scenario);

/// "key: 'written here' here, 'written there' at the peer" for every key whose compared value differs between the two
/// exchange texts (a key present on one side only is listed with "(absent)"), sorted by key.
std::vector<std::string> DifferingScenarioKeys(std::string_view local, std::string_view peer);

}  // namespace nanoteleop::assembly
