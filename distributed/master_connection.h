#pragma once
/// The master process's end of a distributed session (docs/distributed.md): finds the slave process over DDS,
/// checks that both run the same scenario, and gives the session a `SlavePeer` that steps the remote slave.
///
/// `MasterConnection::Connect` creates the master endpoint (teleop_dds/endpoint.h) on dds.domain_id and
/// dds.partition, announces the scenario (assembly::ScenarioExchangeText), waits up to dds.discovery_timeout for the
/// slave's announcement and refuses — config::ScenarioError, one line — a slave of another protocol version, another
/// clock or another scenario (naming every differing key). The slave announces its initial state (the
/// SlaveTickRecord before its first tick), which the session starts from exactly as from an in-process slave.
/// With ros2.enabled the master also publishes its felt force on the ROS 2 handle-wrench topic (PublishRos2), the
/// slave its tip wrench, position and gap (docs/distributed.md, "ROS 2").
///
/// The peer (`MakeSlavePeerFactory`, for runner::RunOptions::slave_peer_factory) stands at the slave's end of the
/// session's link (the link emulator of teleop/link_emulator.h runs in this process for both directions), so what it
/// sends is what an in-process slave would have received:
///   lock step (tick n): take the command the link delivered to the slave's end (if any), publish CommandFrame n,
///     wait for FeedbackFrame n (in slices, so a stop request is seen within 0.1 s; up to dds.lockstep_timeout), hand
///     its feedback to the link and expose its record. The session then composes exactly the doubles of an
///     in-process run: log.csv is byte-identical.
///   A missing, restarted or out-of-step slave ends the run: the record's slave_status becomes kSlaveLinkLost with
///   the reason (tick, timeout) in failure_message, the run loop stops and keeps the log. Destroying the peer
///   publishes the end frame (kMasterSessionEnd) and waits up to 1 s for the slave's acknowledgement.
/// Tick() is noexcept and allocates nothing.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "assembly/distributed_setup.h"
#include "config/scenario.h"
#include "session/session_sample.h"
#include "session/slave_peer.h"
#include "teleop_dds/dds_params.h"
#include "teleop_dds/endpoint.h"
#include "teleop_dds/ros2_topics.h"

namespace nanoteleop::distributed {

struct ConnectOptions {
  teleop_dds::DdsParams::Clock clock = teleop_dds::DdsParams::Clock::kLockstep;
  const std::atomic<bool>* stop = nullptr;  ///< checked while waiting (Ctrl-C); may be null
  /// Real time: the caller's loop keeps the period (the live session's absolute schedule, live/live_session.h), so
  /// the peer's Tick neither sleeps to the end of the period nor counts overruns (the caller does). false: the peer
  /// paces the run loop (`run`, `master`).
  bool caller_paces = false;
};

class MasterConnection : public std::enable_shared_from_this<MasterConnection> {
 public:
  /// See the file comment. Throws config::ScenarioError (bad dds.* key, no slave found, mismatch) or common::Error
  /// (Cyclone refused).
  static std::shared_ptr<MasterConnection> Connect(const config::Scenario& scenario, const ConnectOptions& options);

  /// The factory of the remote slave peer; the connection must outlive the session it builds.
  session::SlavePeerFactory MakeSlavePeerFactory();

  /// With ros2.enabled: publishes the tick's felt force f_A_M as the ROS 2 handle wrench (teleop_dds/ros2_topics.h),
  /// what a ROS 2 device driver renders. noexcept, no allocation; nothing without ros2.enabled.
  void PublishRos2(const session::SessionSample& sample) noexcept;

  const teleop_dds::Announcement& slave_announcement() const noexcept { return slave_; }
  teleop_dds::MasterEndpoint& endpoint() noexcept { return endpoint_; }
  const assembly::DistributedSetup& setup() const noexcept { return setup_; }
  const ConnectOptions& options() const noexcept { return options_; }

  MasterConnection(const assembly::DistributedSetup& setup, const ConnectOptions& options);

 private:
  assembly::DistributedSetup setup_;
  ConnectOptions options_;
  teleop_dds::MasterEndpoint endpoint_;
  teleop_dds::Announcement slave_;
  std::unique_ptr<teleop_dds::Ros2Topics> ros2_;  ///< null without ros2.enabled
};

/// The ROS 2 topics of a scenario with ros2.enabled on dds.domain_id (null otherwise). Throws like Ros2Topics.
std::unique_ptr<teleop_dds::Ros2Topics> MakeRos2Topics(const config::Scenario& scenario,
                                                       const assembly::DistributedSetup& setup);

/// Waits in slices of at most 0.1 s until `wait(slice)` returns other than kTimeout, `timeout_s` has passed
/// (kTimeout) or `*stop` is set (kStopped). noexcept.
template <typename Wait>
teleop_dds::WaitStatus WaitInSlices(double timeout_s, const std::atomic<bool>* stop, Wait&& wait) noexcept;

/// Announces `own` as refused and keeps the endpoint until the peer's refusal has arrived or `linger_s` passed: the
/// peer takes an announcement only while its writer is still matched, so leaving at once could let the peer wait
/// its whole discovery timeout instead of saying why.
template <typename Endpoint>
void RefuseAndLinger(Endpoint& endpoint, teleop_dds::Announcement own, double linger_s);

/// The DdsParams of a scenario's DistributedSetup with `clock`.
teleop_dds::DdsParams MakeDdsParams(const assembly::DistributedSetup& setup, teleop_dds::DdsParams::Clock clock);

/// Why the peer's announcement cannot run with ours: "" when it can; else one line (protocol, clock or the
/// differing scenario keys, from `who`'s point of view, e.g. "the slave").
std::string CheckPeer(const teleop_dds::Announcement& own, const teleop_dds::Announcement& peer, std::string_view who);

// ---------------------------------------------------------------------------------------------------------------

template <typename Wait>
teleop_dds::WaitStatus WaitInSlices(double timeout_s, const std::atomic<bool>* stop, Wait&& wait) noexcept {
  double waited = 0.0;
  constexpr double kSlice_s = 0.1;
  while (true) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) return teleop_dds::WaitStatus::kStopped;
    const double slice = std::min(kSlice_s, timeout_s - waited);
    const teleop_dds::WaitStatus status = wait(slice);
    if (status != teleop_dds::WaitStatus::kTimeout) return status;
    waited += slice;
    if (waited >= timeout_s) return teleop_dds::WaitStatus::kTimeout;
  }
}

template <typename Endpoint>
void RefuseAndLinger(Endpoint& endpoint, teleop_dds::Announcement own, double linger_s) {
  own.state = 1;  // kAnnouncedRefused (distributed/session_frames.h)
  endpoint.Announce(std::move(own));
  const auto start = std::chrono::steady_clock::now();
  teleop_dds::Announcement peer;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < linger_s) {
    if (endpoint.WaitForPeer(0.1, &peer) == teleop_dds::WaitStatus::kReceived && peer.state != 0) return;
  }
}

}  // namespace nanoteleop::distributed
