#pragma once
/// The in-process closed loop of scaled bilateral teleoperation, three-dimensional (issue 4 item 8):
///
///   IntentionScript → HumanOperator → teleop::MasterDevice (Cartesian | Phantom | …) ─┐
///        ▲ f_A_M                                                                     │ measured p_MH, v_MH
///        └── passivity observer/controller ◄── bilateral controller ◄── ScalingMap ◄─┘
///                                                  │ MasterCommand          ▲ SlaveFeedback
///                                   ═══ teleop transport seam (EmulatedInProcessLink: delay, loss, …) ═══
///                                                  ▼                        │
///            slave servo (stage X, Y: ideal | 2nd order; Z: SlaveModel) → cantilever → force sensor
///
/// Two objects, one per side of the seam, each with a `Tick()`: MasterSide (session/master_side.h) and SlaveSide
/// (session/slave_side.h), the latter behind `SlavePeer` (session/slave_peer.h) so it may run in another process. They exchange ONLY `MasterCommand` and `SlaveFeedback` (sequence number + timestamp)
/// through `MasterSideTransport` / `SlaveSideTransport`, so a DDS transport between two processes can replace the
/// emulated in-process link (teleop/link_emulator.h) without touching controllers or the plant. The master side drives its device only through
/// `teleop::MasterDevice` (teleop/master_device.h): the simulated device of `params.master.device`, or one the
/// caller gives (the second constructor).
/// `Session` owns both sides and the link and steps them at the loop rate: master tick n, then slave tick n.
/// With zero transport delay the command of master tick n is used by slave tick n, and the feedback of slave
/// tick n by master tick n + 1 (one tick of round-trip latency is inherent in the sampled loop).
///
/// Frames and signs (docs/conventions.md, scaling/workspace_box.h): M master base, H handle, S stage (origin at the
/// centre of travel), T tip; z away from the sample on both sides. The sample surface is the plane
/// z = `surface_z_S` in S, so the piezo position of the slave model is Z = p_ST.z − surface_z_S, the gap d and
/// deflection δ are those of simulation/slave_model.h, and f_T_S.z > 0 is repulsive.
/// The optional particle plant (slave side) and path-guidance fixture (master side), both off by default, leave
/// every computation of the session unchanged when off.
/// Real time: everything is allocated and validated at construction (common::ValidationError); `Step()` is
/// noexcept, never allocates and never throws. Failures are status codes: a slave failure sets kSlaveFault in the
/// feedback (controllers then stop), the failure message is kept in the SlaveSide.
/// Determinism: one seed; every noise source gets a substream RandomGenerator(seed).Split(StreamId(name)):
/// "transport.command", "transport.feedback" (loss patterns), "sensor" (detector noise; its own
/// "sensor.normal_detector"/"sensor.lateral_detector" below that). Same seed → bit-identical sample streams.
/// Units: SI everywhere (m, m/s, N, J, s).

#include <cstdint>
#include <functional>
#include <memory>

#include "session/master_side.h"
#include "session/sample_ring_buffer.h"
#include "session/session_params.h"
#include "session/session_sample.h"
#include "session/slave_peer.h"
#include "session/slave_side.h"
#include "teleop/master_device.h"
#include "teleop/link_emulator.h"

namespace nanoteleop::session {

/// Owns the link and both sides; steps them at the loop rate and produces samples and the summary.
class Session {
 public:
  using SampleCallback = std::function<void(const SessionSample&)>;

  /// Validates `params` and builds everything (the only place that allocates), the master's device from
  /// `params.master.device` (MakeSessionMasterDevice). `ring` (optional, not owned, must outlive the session)
  /// receives every sample; so does `callback` (optional; it must not allocate if the caller needs an
  /// allocation-free loop).
  explicit Session(const SessionParams& params, SampleRingBuffer* ring = nullptr, SampleCallback callback = {});
  /// The same around the caller's device (non-null, at rest at the intention's start, stepping at the loop rate;
  /// with `params.master.lump_arm_mass` it must carry the operator's arm mass, as MakeSessionMasterDevice does);
  /// `params.master.device` is then not used.
  Session(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> device, SampleRingBuffer* ring = nullptr,
          SampleCallback callback = {});
  /// The same with the slave built by `make_slave` around the slave's end of the session's link (session/slave_peer.h):
  /// a slave in another process (distributed/) whose records the session composes exactly as the in-process one's.
  Session(const SessionParams& params, const SlavePeerFactory& make_slave, SampleRingBuffer* ring = nullptr,
          SampleCallback callback = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// One loop tick: master tick, slave tick, sample, summary. noexcept, no allocation. Returns the sample.
  const SessionSample& Step() noexcept;
  /// Steps until the configured duration is reached (or `max_ticks`, if > 0). Returns the number of ticks run.
  std::uint64_t Run(std::uint64_t max_ticks = 0) noexcept;

  /// Number of ticks of the configured duration: ceil(duration·rate − 1e-6).
  std::uint64_t num_ticks_total() const noexcept;
  bool finished() const noexcept;
  const SessionSample& last_sample() const noexcept;
  /// Summary so far (rms values finalised on every call).
  SessionSummary summary() const noexcept;

  const SessionParams& params() const noexcept;
  const MasterSide& master() const noexcept;
  /// The master side for a live operator's inputs between ticks (MasterSide::SteerIntention, EmergencyStop,
  /// RequestReEnable: live/live_session.h); never during Step.
  MasterSide& mutable_master() noexcept;
  /// The slave as the session sees it, and the record of its last tick (in-process or remote alike).
  const SlavePeer& slave_peer() const noexcept;
  const SlaveTickRecord& slave_record() const noexcept;
  /// The in-process slave; only for a session whose slave is local (`slave_peer().local()` non-null).
  const SlaveSide& slave() const noexcept;
  const teleop::EmulatedInProcessLink& link() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nanoteleop::session
