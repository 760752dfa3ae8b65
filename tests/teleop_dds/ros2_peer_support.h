#pragma once
// Test-only: how a test starts a plain Cyclone peer process (ros2_wire_peer, ros2_fake_driver) — a loopback-only
// configuration of its own in CYCLONEDDS_URI (this process has CYCLONEDDS_URI unset: the module's embedded one).

#include <string>

namespace nanoteleop::teleop_dds::testing {

inline constexpr char kPeerConfig[] =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery></Domain></CycloneDDS>";

/// The shell command running `program` with `arguments` on kPeerConfig.
inline std::string PeerCommand(const std::string& program, const std::string& arguments) {
  return std::string("CYCLONEDDS_URI='") + kPeerConfig + "' " + program + " " + arguments;
}

}  // namespace nanoteleop::teleop_dds::testing
