#pragma once
/// Network link emulator: a decorator in front of any `teleop/transport.h` transport (the in-process link, or the
/// DDS transport of teleop_dds/) that delays, jitters, loses, reorders, duplicates and cuts messages, in the time
/// of a `Clock` (simulated time in a lock-step run, the wall clock in a live session). docs/models.md §10.5.
///
/// One direction (`EmulatedChannel`), per message sent at time t on the sender's clock, in this order:
///   1. outage: t inside any [start, start + duration) of `outages` → lost (counted as `lost_outage`);
///   2. loss: the two-state Gilbert–Elliott chain (Gilbert, Bell Syst. Tech. J. 39, 1253 (1960); Elliott, ibid. 42,
///      1977 (1963)) in its simple form — every message in the Bad state is lost, none in Good. With stationary loss
///      p and mean burst length L: P(B→G) = 1/L, P(G→B) = p/(L(1 − p)), so the stationary P(B) = p and a run of
///      losses is geometric with mean L. L = 1 is the independent (Bernoulli) case, drawn directly (U < p). The chain
///      starts in Good;
///   3. reorder: with probability `reorder_probability` the message skips the delay and arrives at t (netem's
///      "reorder"), overtaking those in flight;
///   4. delay: otherwise it arrives at t + delay + jitter·(2U − 1) (uniform in [delay − jitter, delay + jitter]);
///   5. duplicate: with probability `duplicate_probability` a copy is sent as well, with its own delay draw.
/// Every send draws the same five uniforms whatever happens to it, so the delivery schedule depends only on the seed
/// and the send times (bit for bit, xoshiro256** of common/random.h).
///
/// Delivery (`Pump(now)`): every message with arrival ≤ now + 1 ns (so that a delay that is a whole number of ticks
/// is not lost to rounding of the tick times) is forwarded to the wrapped transport in arrival order (ties in send
/// order). The link is latest-value (DDS KEEP_LAST 1 with BY_SOURCE_TIMESTAMP destination order): a message whose
/// sequence is not newer than the last one forwarded can never become the receiver's value and is dropped as
/// `stale` — a reordered link therefore shows up at the receiver as older samples and gaps, never as going back.
///
/// Storage: a binary heap of in-flight messages whose capacity is fixed at construction from the sender's rate,
/// capacity = 2·(⌈(delay + jitter)·rate⌉ + 2) (each send can add two); a send that finds it full is dropped and
/// counted (`overflow`), so Send and Pump never allocate and never throw.
///
/// The decorators (`EmulatedMasterSideTransport`, `EmulatedSlaveSideTransport`) emulate the direction they send
/// into and pump it on every call; `EmulatedInProcessLink` joins both over a zero-delay `InProcessLink` and pumps
/// both directions on every call of either end, so in one process a message is delivered at the first call on
/// either side at or after its arrival time.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <type_traits>
#include <vector>
#include <algorithm>

#include "common/random.h"
#include "teleop/messages.h"
#include "teleop/transport.h"

namespace nanoteleop::teleop {

/// The time base of the link emulator, s.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double NowSeconds() const noexcept = 0;
};

/// A clock its owner sets (lock-step simulation: the session sets the simulated time before each tick).
class ManualClock final : public Clock {
 public:
  void Set(double now_s) noexcept { now_s_ = now_s; }
  double NowSeconds() const noexcept override { return now_s_; }

 private:
  double now_s_ = 0.0;
};

/// An interval in which the link carries nothing, on the sender's clock.
struct LinkOutage {
  double start_s = 0.0;     ///< s, >= 0
  double duration_s = 0.0;  ///< s, > 0
};

/// The most outage intervals one direction takes (a longer schedule is a loss process, not a list).
inline constexpr std::size_t kMaxLinkOutages = 10000;

namespace internal {
struct OutageInterval {
  double start_s;  // s
  double end_s;    // s, start_s + duration_s of the outage that ends last
};
}  // namespace internal

/// One direction of an emulated link. The defaults are a perfect link (no delay, nothing lost).
struct LinkDirectionParams {
  double delay_s = 0.0;                ///< one-way base delay, s, >= 0
  double jitter_s = 0.0;               ///< half-width of the uniform delay spread, s, in [0, delay_s]
  double loss_probability = 0.0;       ///< stationary probability that a message is lost, in [0, 1)
  double loss_burst_length = 1.0;      ///< mean number of consecutive losses, >= 1 (1 = independent losses)
  double reorder_probability = 0.0;    ///< probability that a message skips the delay, in [0, 1]
  double duplicate_probability = 0.0;  ///< probability that a message is sent twice, in [0, 1]
  std::vector<LinkOutage> outages;     ///< intervals in which every message is lost (any order, may overlap)
  std::uint64_t seed = 1;              ///< the delivery schedule's random stream

  /// True when the direction changes nothing (then the emulator forwards at once, in send order).
  bool perfect() const noexcept;
  /// Throws common::ValidationError naming `name`.field, the value and the rule, e.g.
  /// "link.command.jitter_s (0.2 s) must be <= delay_s (0.1 s)". Also: P(G→B) = p/(L(1 − p)) must be <= 1.
  void ValidateOrThrow(std::string_view name = "link") const;
};

/// What one direction did, counted since construction.
struct LinkDirectionStats {
  std::uint64_t sent = 0;         ///< Send calls
  std::uint64_t lost = 0;         ///< lost by the loss chain
  std::uint64_t lost_outage = 0;  ///< lost in an outage
  std::uint64_t reordered = 0;    ///< sent without delay (may overtake)
  std::uint64_t duplicated = 0;   ///< extra copies sent
  std::uint64_t overflow = 0;     ///< dropped because the in-flight store was full
  std::uint64_t forwarded = 0;    ///< handed to the wrapped transport
  std::uint64_t stale = 0;        ///< arrived after a newer message and dropped
  std::uint64_t in_flight = 0;    ///< held now
};

/// One emulated direction for a message type with `sequence` (uint64) and `timestamp_s` fields.
template <typename Message>
class EmulatedChannel {
  static_assert(std::is_trivially_copyable_v<Message>);

 public:
  /// `max_send_rate_hz` (> 0): the most sends per second the sender makes; it sizes the in-flight store. Throws
  /// common::ValidationError for invalid params.
  EmulatedChannel(const LinkDirectionParams& params, double max_send_rate_hz, std::string_view name = "link");

  /// Takes a message sent at `now_s` (never allocates; drops it into `overflow` when the store is full).
  void Send(const Message& message, double now_s) noexcept;

  /// Forwards every message due by `now_s` to `forward(const Message&)`, in arrival order.
  template <typename Forward>
  void Pump(double now_s, Forward&& forward) noexcept;

  const LinkDirectionStats& stats() const noexcept { return stats_; }
  /// `timestamp_s` of the newest message forwarded (what a latest-value receiver holds), NaN before the first, s.
  double newest_forwarded_timestamp_s() const noexcept { return newest_forwarded_timestamp_s_; }
  const LinkDirectionParams& params() const noexcept { return params_; }
  std::size_t capacity() const noexcept { return capacity_; }

  /// Arrivals within this of a pump time count as due at it, s.
  static constexpr double kArrivalTolerance_s = 1e-9;

 private:
  struct InFlight {
    double arrival_s;
    std::uint64_t order;  // send order, for ties
    Message message;
  };
  static bool Later(const InFlight& a, const InFlight& b) noexcept {
    return a.arrival_s > b.arrival_s || (a.arrival_s == b.arrival_s && a.order > b.order);
  }
  bool InOutage(double t) const noexcept;
  bool DrawLoss(double u) noexcept;
  void Enqueue(const Message& message, double arrival_s) noexcept;

  const LinkDirectionParams params_;
  const bool perfect_;
  const double good_to_bad_;  // P(G→B) of the Gilbert–Elliott chain
  const double bad_to_good_;  // P(B→G)
  // The outages merged into disjoint intervals sorted by start, so a send looks its time up in O(log n).
  const std::vector<internal::OutageInterval> merged_outages_;
  std::size_t capacity_;
  std::vector<InFlight> heap_;  // reserved to capacity_ at construction
  common::RandomGenerator rng_;
  bool bad_state_ = false;
  std::uint64_t order_ = 0;
  bool have_forwarded_ = false;
  std::uint64_t last_forwarded_sequence_ = 0;
  double newest_forwarded_timestamp_s_ = std::numeric_limits<double>::quiet_NaN();
  LinkDirectionStats stats_;
};

/// Both directions of an emulated link.
struct LinkParams {
  LinkDirectionParams command;   ///< master → slave
  LinkDirectionParams feedback;  ///< slave → master
  void ValidateOrThrow(std::string_view name = "link") const;
};

/// The master's end, emulating the command direction in front of `inner`.
class EmulatedMasterSideTransport final : public MasterSideTransport {
 public:
  EmulatedMasterSideTransport(MasterSideTransport& inner, const LinkDirectionParams& command,
                              double command_rate_hz, const Clock& clock);
  bool SendCommand(const MasterCommand& command) noexcept override;
  bool ReceiveLatestFeedback(SlaveFeedback* out) noexcept override;
  void Pump() noexcept;
  const EmulatedChannel<MasterCommand>& channel() const noexcept { return channel_; }

 private:
  MasterSideTransport& inner_;
  const Clock& clock_;
  EmulatedChannel<MasterCommand> channel_;
};

/// The slave's end, emulating the feedback direction in front of `inner`.
class EmulatedSlaveSideTransport final : public SlaveSideTransport {
 public:
  EmulatedSlaveSideTransport(SlaveSideTransport& inner, const LinkDirectionParams& feedback,
                             double feedback_rate_hz, const Clock& clock);
  bool SendFeedback(const SlaveFeedback& feedback) noexcept override;
  bool ReceiveLatestCommand(MasterCommand* out) noexcept override;
  void Pump() noexcept;
  const EmulatedChannel<SlaveFeedback>& channel() const noexcept { return channel_; }

 private:
  SlaveSideTransport& inner_;
  const Clock& clock_;
  EmulatedChannel<SlaveFeedback> channel_;
};

/// Both ends in one process: an emulated link over a zero-delay in-process link. Either end's calls pump both
/// directions, so delivery does not wait for the sending side's next tick.
class EmulatedInProcessLink {
 public:
  EmulatedInProcessLink(const LinkParams& params, double master_rate_hz, double slave_rate_hz, const Clock& clock);
  EmulatedInProcessLink(const EmulatedInProcessLink&) = delete;
  EmulatedInProcessLink& operator=(const EmulatedInProcessLink&) = delete;

  MasterSideTransport& master_side() noexcept { return master_end_; }
  SlaveSideTransport& slave_side() noexcept { return slave_end_; }
  const EmulatedChannel<MasterCommand>& command_channel() const noexcept { return master_.channel(); }
  const EmulatedChannel<SlaveFeedback>& feedback_channel() const noexcept { return slave_.channel(); }
  void Pump() noexcept {
    master_.Pump();
    slave_.Pump();
  }

 private:
  class MasterEnd final : public MasterSideTransport {
   public:
    explicit MasterEnd(EmulatedInProcessLink* link) : link_(link) {}
    bool SendCommand(const MasterCommand& command) noexcept override;
    bool ReceiveLatestFeedback(SlaveFeedback* out) noexcept override;

   private:
    EmulatedInProcessLink* link_;
  };
  class SlaveEnd final : public SlaveSideTransport {
   public:
    explicit SlaveEnd(EmulatedInProcessLink* link) : link_(link) {}
    bool SendFeedback(const SlaveFeedback& feedback) noexcept override;
    bool ReceiveLatestCommand(MasterCommand* out) noexcept override;

   private:
    EmulatedInProcessLink* link_;
  };

  InProcessLink inner_;
  EmulatedMasterSideTransport master_;
  EmulatedSlaveSideTransport slave_;
  MasterEnd master_end_{this};
  SlaveEnd slave_end_{this};
};

// ---------------------------------------------------------------------------------------------------------------

namespace internal {
/// P(G→B) and P(B→G) of the Gilbert–Elliott chain with stationary loss p and mean burst length L.
inline double GoodToBad(double p, double burst) { return burst > 1.0 ? p / (burst * (1.0 - p)) : p; }
inline double BadToGood(double burst) { return burst > 1.0 ? 1.0 / burst : 1.0; }
std::size_t InFlightCapacity(const LinkDirectionParams& params, double max_send_rate_hz, std::string_view name);
/// `outages` as disjoint [start, end) intervals sorted by start (overlapping or touching ones joined).
std::vector<OutageInterval> MergeOutages(const std::vector<LinkOutage>& outages);
/// Whether t lies in one of `merged` (the output of MergeOutages); O(log n), noexcept.
bool InMergedOutage(const std::vector<OutageInterval>& merged, double t) noexcept;
}  // namespace internal

template <typename Message>
EmulatedChannel<Message>::EmulatedChannel(const LinkDirectionParams& params, double max_send_rate_hz,
                                          std::string_view name)
    : params_((params.ValidateOrThrow(name), params)),
      perfect_(params.perfect()),
      good_to_bad_(internal::GoodToBad(params.loss_probability, params.loss_burst_length)),
      bad_to_good_(internal::BadToGood(params.loss_burst_length)),
      merged_outages_(internal::MergeOutages(params.outages)),
      capacity_(internal::InFlightCapacity(params, max_send_rate_hz, name)),
      rng_(params.seed) {
  heap_.reserve(capacity_);
}

template <typename Message>
bool EmulatedChannel<Message>::InOutage(double t) const noexcept {
  return internal::InMergedOutage(merged_outages_, t);
}

template <typename Message>
bool EmulatedChannel<Message>::DrawLoss(double u) noexcept {
  if (params_.loss_probability <= 0.0) return false;
  if (params_.loss_burst_length <= 1.0) return u < params_.loss_probability;
  // The state decides this message; the same draw then moves the chain (u < P(leave) leaves the state).
  const bool lost = bad_state_;
  if (bad_state_) {
    if (u < bad_to_good_) bad_state_ = false;
  } else if (u < good_to_bad_) {
    bad_state_ = true;
  }
  return lost;
}

template <typename Message>
void EmulatedChannel<Message>::Enqueue(const Message& message, double arrival_s) noexcept {
  if (heap_.size() >= capacity_) {
    ++stats_.overflow;
    return;
  }
  heap_.push_back(InFlight{arrival_s, order_++, message});
  std::push_heap(heap_.begin(), heap_.end(), Later);
  stats_.in_flight = heap_.size();
}

template <typename Message>
void EmulatedChannel<Message>::Send(const Message& message, double now_s) noexcept {
  ++stats_.sent;
  if (perfect_) {
    Enqueue(message, now_s);
    return;
  }
  const double u_loss = rng_.Uniform();
  const double u_reorder = rng_.Uniform();
  const double u_delay = rng_.Uniform();
  const double u_duplicate = rng_.Uniform();
  const double u_duplicate_delay = rng_.Uniform();
  // The chain advances on every send (an outage does not freeze it), so outages do not shift the loss pattern.
  const bool lost = DrawLoss(u_loss);
  if (InOutage(now_s)) {
    ++stats_.lost_outage;
    return;
  }
  if (lost) {
    ++stats_.lost;
    return;
  }
  const auto delayed = [&](double u) { return now_s + params_.delay_s + params_.jitter_s * (2.0 * u - 1.0); };
  if (u_reorder < params_.reorder_probability) {
    ++stats_.reordered;
    Enqueue(message, now_s);
  } else {
    Enqueue(message, delayed(u_delay));
  }
  if (u_duplicate < params_.duplicate_probability) {
    ++stats_.duplicated;
    Enqueue(message, delayed(u_duplicate_delay));
  }
}

template <typename Message>
template <typename Forward>
void EmulatedChannel<Message>::Pump(double now_s, Forward&& forward) noexcept {
  while (!heap_.empty() && heap_.front().arrival_s <= now_s + kArrivalTolerance_s) {
    std::pop_heap(heap_.begin(), heap_.end(), Later);
    const Message message = heap_.back().message;
    heap_.pop_back();
    if (have_forwarded_ && message.sequence <= last_forwarded_sequence_) {
      ++stats_.stale;
      continue;
    }
    have_forwarded_ = true;
    last_forwarded_sequence_ = message.sequence;
    newest_forwarded_timestamp_s_ = message.timestamp_s;
    ++stats_.forwarded;
    forward(message);
  }
  stats_.in_flight = heap_.size();
}

}  // namespace nanoteleop::teleop
