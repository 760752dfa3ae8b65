#pragma once
/// One end of a master–slave link over Cyclone DDS (docs/distributed.md, "Transport and QoS"): `MasterEndpoint`
/// publishes CommandFrames and receives FeedbackFrames, `SlaveEndpoint` the reverse; both announce themselves and
/// wait for the peer's announcement. Plain C++ on the outside (pimpl); no Cyclone type is visible.
///
/// Topics and QoS (the streams' QoS follows DdsParams::clock; every publisher and subscriber has the partition):
///   nanoteleop/command   CommandFrame   master → slave
///   nanoteleop/feedback  FeedbackFrame  slave → master
///       lockstep: RELIABLE, KEEP_LAST 1, VOLATILE. Strict alternation (command n, feedback n, command n + 1) keeps at
///                 most one frame per stream in flight, so a depth of 1 never overwrites an unacknowledged frame;
///                 reliability is what matters, because a lost frame would stall both sides until their timeout.
///       realtime: BEST_EFFORT, KEEP_LAST 1, VOLATILE, DEADLINE deadline_s on writer and reader. Each side ticks on
///                 its own clock and wants only the newest frame: a retransmitted old frame is worth less than the
///                 next one, and a lost one is superseded a period later. The reader counts a deadline miss for
///                 every deadline_s without a frame (requested-deadline-missed status).
///                 The reader's listener takes each frame into a mailbox as it is delivered (TakeNewest), so no
///                 application thread is woken per frame: each side's tick thread wakes on its own clock only.
///   nanoteleop/announcement/master, nanoteleop/announcement/slave  Announcement, one topic per role
///       RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (writer and reader): the newest announcement of each side is kept
///       by its writer and handed to a reader that appears later, so the two processes may start in either order.
///
/// Participant configuration (`ConfigSource`): with CYCLONEDDS_URI set (non-empty) Cyclone reads it; otherwise the
/// endpoint creates its domain with the shipped loopback-only configuration (teleop_dds/loopback_config.h), so
/// tests and default runs never leave the host. Cyclone's domains are per process: the participants of teleop_dds/
/// on one domain (endpoints and the ROS 2 side, ros2_topics.h) share it (teleop_dds/internal/domain_reference.h),
/// the last one deletes it.
///
/// Per tick: Publish, WaitFrame and TakeNewest are noexcept and allocate nothing (the C samples are allocated once,
/// at construction); Announce and WaitForPeer allocate (strings) and are for start-up and re-joining. One thread
/// uses an endpoint at a time, except RequestStop, which any thread may call to wake a blocked wait; it is not
/// async-signal-safe: a signal handler sets a flag that a normal thread turns into RequestStop (never dds_delete
/// from a signal handler).
///
/// Shutdown: the destructor deletes the participant and everything under it at once. A reliable frame written just
/// before may still be unacknowledged: call WaitForAcknowledgements first when the peer must get it.

#include <cstdint>
#include <memory>
#include <string_view>

#include "teleop_dds/config_source.h"
#include "teleop_dds/dds_params.h"
#include "teleop_dds/frames.h"

namespace nanoteleop::teleop_dds {

namespace internal {
class EndpointCore;
}  // namespace internal

/// What a wait or take found.
enum class WaitStatus {
  kReceived,        ///< the frame asked for (or the peer's announcement) is in `*out`
  kNothingNew,      ///< TakeNewest: no frame since the last one returned
  kTimeout,         ///< nothing within the timeout
  kPeerRestarted,   ///< a frame of another incarnation than the announced peer's is in `*out`: re-join (WaitForPeer)
  kUnexpectedTick,  ///< WaitFrame: a frame of the peer with a later tick than asked is in `*out` (lock step broken)
  kStopped,         ///< RequestStop was called
};
std::string_view WaitStatusName(WaitStatus status) noexcept;

/// Counted since construction.
struct EndpointCounters {
  std::uint64_t frames_sent = 0;       ///< Publish calls Cyclone accepted
  std::uint64_t publish_failures = 0;  ///< Publish calls Cyclone refused
  std::uint64_t frames_received = 0;   ///< valid frames taken from the stream
  std::uint64_t frames_stale = 0;      ///< taken and dropped: an older tick than asked (WaitFrame) or returned before
  std::uint64_t deadline_misses = 0;   ///< realtime: the stream reader's requested-deadline-missed total
};

/// `Sent` / `Received`: CommandFrame / FeedbackFrame (MasterEndpoint) or the reverse (SlaveEndpoint).
template <typename Sent, typename Received>
class Endpoint {
 public:
  /// Validates `params` (common::ValidationError) and creates the participant, topics, writers, readers and
  /// waitsets; throws common::Error naming the Cyclone call and its error when Cyclone refuses.
  explicit Endpoint(const DdsParams& params);
  ~Endpoint();
  Endpoint(Endpoint&&) noexcept;
  Endpoint& operator=(Endpoint&&) noexcept;

  Role role() const noexcept;
  std::uint64_t incarnation() const noexcept;
  ConfigSource config_source() const noexcept;
  const DdsParams& params() const noexcept;

  /// Publishes this side's announcement (replacing the previous one for late joiners). Sets `role`, `incarnation`,
  /// `protocol_version` and `clock` to this endpoint's own and returns what was sent. Throws common::Error when
  /// Cyclone refuses the write.
  Announcement Announce(Announcement own);

  /// Waits until the peer's announcement has arrived and both streams have matched the peer's participant (the
  /// writer its reader, the reader its writer), so the first frame is not lost; then writes the announcement to
  /// `*peer`, takes its incarnation as the peer's, and returns kReceived. After a kPeerRestarted it waits for an
  /// announcement of an incarnation other than the one it had. A peer whose `clock` or `protocol_version` differs
  /// from this endpoint's is returned as soon as its announcement arrives (its streams cannot match, or must not
  /// run): the caller refuses it by those fields; so is one whose `state` is not 0 (a peer that refused and is
  /// leaving, whose streams may never match). kTimeout, kStopped otherwise (`*peer` untouched).
  WaitStatus WaitForPeer(double timeout_s, Announcement* peer);

  /// Sets `frame.incarnation` and `frame.source_timestamp_ns` to this endpoint's incarnation and the current wall
  /// clock (also the DDS source timestamp) and writes it. false when Cyclone refuses (counted). noexcept, no
  /// allocation.
  bool Publish(const Sent& frame) noexcept;

  /// Waits up to `timeout_s` for the peer's frame of `tick` (lock step; on the real-time clock the newest frame the
  /// listener deposited, woken by it). Frames of the peer with an earlier tick are
  /// dropped (frames_stale); a frame of another incarnation ends the wait with kPeerRestarted, one with a later tick
  /// with kUnexpectedTick (both written to `*out`). Before any WaitForPeer the first frame's incarnation is taken as
  /// the peer's. `*out` is written only when the status says so. noexcept, no allocation.
  WaitStatus WaitFrame(std::uint64_t tick, double timeout_s, Received* out) noexcept;

  /// Real time: the newest frame received since the last call, without waiting: kReceived (a frame of the peer
  /// with a later tick than the last returned), kPeerRestarted (another incarnation), kNothingNew, or kStopped.
  /// On the real-time clock the frame is already in the process: the stream reader's listener takes every frame,
  /// on the thread Cyclone delivers it on (its receive thread for a peer in another process; the publishing thread
  /// within one process), into a mailbox (common/latest_value.h) the moment it arrives, so a tick reads it without a
  /// DDS call and no thread is woken per frame; `*receipt_ns` (if given) is when the listener had it, on
  /// CLOCK_MONOTONIC (ns). In lock step it is left as it was (the frame is taken from the reader now). noexcept,
  /// no allocation.
  WaitStatus TakeNewest(Received* out, std::int64_t* receipt_ns = nullptr) noexcept;
  /// A function run on the delivering thread (see TakeNewest) for every frame the real-time listener deposits,
  /// right after the deposit: for a reflex that must answer before any tick thread could wake (the round-trip benchmark's echo,
  /// docs/performance.md). It must be short and must not block; it may call Publish, and then no other thread
  /// may publish on this endpoint. Set it before WaitForPeer; nullptr removes it. Real-time clock only (lock step
  /// has no listener). noexcept.
  using ReceiveHook = void (*)(const Received& frame, void* context) noexcept;
  void SetReceiveHook(ReceiveHook hook, void* context) noexcept;

  /// Wakes every wait of this endpoint now and makes every later one return kStopped at once. Any thread;
  /// noexcept; not async-signal-safe.
  void RequestStop() noexcept;
  bool stop_requested() const noexcept;

  /// Waits up to `timeout_s` until every matched reader has acknowledged this endpoint's reliable writes (lock-step
  /// frames, announcements). true when all were acknowledged.
  bool WaitForAcknowledgements(double timeout_s) noexcept;

  EndpointCounters counters() const noexcept;

 private:
  std::unique_ptr<internal::EndpointCore> core_;
};

using MasterEndpoint = Endpoint<CommandFrame, FeedbackFrame>;
using SlaveEndpoint = Endpoint<FeedbackFrame, CommandFrame>;

extern template class Endpoint<CommandFrame, FeedbackFrame>;
extern template class Endpoint<FeedbackFrame, CommandFrame>;

}  // namespace nanoteleop::teleop_dds
