#include "teleop_dds/endpoint.h"

#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <optional>
#include <random>
#include <string>
#include <type_traits>

#include "common/enum_names.h"
#include "common/latest_value.h"
#include "common/error.h"
#include "teleop_dds/internal/dds_entity.h"
#include "teleop_dds/internal/domain_reference.h"
#include "teleop_dds/internal/wire_conversion.h"

namespace nanoteleop::teleop_dds {
namespace {

constexpr common::NameTable<WaitStatus, 6> kWaitStatusNames = {{
    {WaitStatus::kReceived, "received"},
    {WaitStatus::kNothingNew, "nothing_new"},
    {WaitStatus::kTimeout, "timeout"},
    {WaitStatus::kPeerRestarted, "peer_restarted"},
    {WaitStatus::kUnexpectedTick, "unexpected_tick"},
    {WaitStatus::kStopped, "stopped"},
}};

constexpr const char* kCommandTopic = "nanoteleop/command";
constexpr const char* kFeedbackTopic = "nanoteleop/feedback";
constexpr const char* kMasterAnnouncementTopic = "nanoteleop/announcement/master";
constexpr const char* kSlaveAnnouncementTopic = "nanoteleop/announcement/slave";

// Reliable writes block at most this long when the writer's history is full (KEEP_LAST 1 never is).
constexpr dds_duration_t kMaxBlocking = DDS_MSECS(100);
// A peer wait re-checks the match state at least this often (a status change it missed costs no more than this).
constexpr dds_duration_t kPeerPollInterval = DDS_MSECS(50);
// Longer timeouts are waited as this (about 11 days): keeps the arithmetic in range.
constexpr double kMaxTimeout_s = 1e6;
// The most matched endpoints inspected per stream when looking for the peer's participant.
constexpr std::size_t kMaxMatchedEndpoints = 32;

// "domain 3, partition "nanoteleop"": how an error names the endpoint.
std::string Context(const DdsParams& params) {
  return "domain " + std::to_string(params.domain_id) + ", partition \"" + params.partition + "\"";
}

[[noreturn]] void ThrowDdsError(std::string_view call, dds_return_t code, const DdsParams& params) {
  throw common::Error("teleop_dds: " + std::string(call) + " failed: " + dds_strretcode(code) + " (" +
                      Context(params) + ")");
}

internal::DdsEntity Created(dds_entity_t handle, std::string_view call, const DdsParams& params) {
  if (handle <= 0) ThrowDdsError(call, handle, params);
  return internal::DdsEntity(handle);
}

void Check(dds_return_t code, std::string_view call, const DdsParams& params) {
  if (code < 0) ThrowDdsError(call, code, params);
}

struct QosDeleter {
  void operator()(dds_qos_t* qos) const noexcept { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

Qos PartitionQos(const DdsParams& params) {
  Qos qos(dds_create_qos());
  dds_qset_partition1(qos.get(), params.partition.c_str());
  return qos;
}

// The streams' QoS (endpoint.h, "Topics and QoS").
Qos StreamQos(const DdsParams& params) {
  Qos qos(dds_create_qos());
  if (params.clock == DdsParams::Clock::kLockstep) {
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  } else {
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_deadline(qos.get(), static_cast<dds_duration_t>(std::llround(params.deadline_s * 1e9)));
  }
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  return qos;
}

// The announcements' QoS: the newest of each side kept for late joiners.
Qos AnnouncementQos() {
  Qos qos(dds_create_qos());
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return qos;
}

std::uint64_t DrawIncarnation() {
  std::random_device device;
  std::uint64_t value = 0;
  while (value == 0) value = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  return value;
}

// The end of a wait on the monotonic clock; a negative or NaN timeout is 0.
class Deadline {
 public:
  explicit Deadline(double timeout_s) noexcept
      : end_(std::chrono::steady_clock::now() +
             std::chrono::nanoseconds(static_cast<std::int64_t>(
                 (timeout_s > 0.0 ? std::min(timeout_s, kMaxTimeout_s) : 0.0) * 1e9))) {}
  /// ns left, >= 0.
  dds_duration_t Remaining() const noexcept {
    const auto left = end_ - std::chrono::steady_clock::now();
    return std::max<dds_duration_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
  }

 private:
  std::chrono::steady_clock::time_point end_;
};

// CLOCK_MONOTONIC, ns: the clock of a frame's receipt time (endpoint.h, TakeNewest).
std::int64_t MonotonicNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

bool SameGuid(const dds_guid_t& a, const dds_guid_t& b) noexcept { return std::memcmp(a.v, b.v, sizeof a.v) == 0; }

// True when one of the endpoints matched with `entity` belongs to `participant`.
template <typename ListMatched, typename MatchedData>
bool MatchedWith(dds_entity_t entity, const dds_guid_t& participant, ListMatched list, MatchedData data) {
  dds_instance_handle_t handles[kMaxMatchedEndpoints];
  const dds_return_t n = list(entity, handles, kMaxMatchedEndpoints);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, kMaxMatchedEndpoints); ++i) {
    dds_builtintopic_endpoint_t* endpoint = data(entity, handles[i]);
    if (endpoint == nullptr) continue;
    const bool same = SameGuid(endpoint->participant_key, participant);
    dds_builtintopic_free_endpoint(endpoint);
    if (same) return true;
  }
  return false;
}

}  // namespace

std::string_view WaitStatusName(WaitStatus status) noexcept { return common::NameOf(kWaitStatusNames, status); }

namespace internal {

/// Everything an endpoint owns; see endpoint.h. Members in creation order (destroyed in reverse).
class EndpointCore {
 public:
  EndpointCore(const DdsParams& params, Role role)
      : params_((params.ValidateOrThrow(), params)),
        role_(role),
        incarnation_(DrawIncarnation()),
        domain_(params.domain_id, Context(params_)) {
    participant_ = Created(dds_create_participant(params_.domain_id, nullptr, nullptr), "dds_create_participant",
                           params_);
    const Qos partition = PartitionQos(params_);
    publisher_ = Created(dds_create_publisher(participant_.get(), partition.get(), nullptr), "dds_create_publisher",
                         params_);
    subscriber_ = Created(dds_create_subscriber(participant_.get(), partition.get(), nullptr),
                          "dds_create_subscriber", params_);
    command_topic_ = Created(dds_create_topic(participant_.get(), &nanoteleop_wire_CommandFrame_desc, kCommandTopic,
                                              nullptr, nullptr),
                             "dds_create_topic(nanoteleop/command)", params_);
    feedback_topic_ = Created(dds_create_topic(participant_.get(), &nanoteleop_wire_FeedbackFrame_desc,
                                               kFeedbackTopic, nullptr, nullptr),
                              "dds_create_topic(nanoteleop/feedback)", params_);
    master_announcement_topic_ = Created(dds_create_topic(participant_.get(), &nanoteleop_wire_Announcement_desc,
                                                          kMasterAnnouncementTopic, nullptr, nullptr),
                                         "dds_create_topic(nanoteleop/announcement/master)", params_);
    slave_announcement_topic_ = Created(dds_create_topic(participant_.get(), &nanoteleop_wire_Announcement_desc,
                                                         kSlaveAnnouncementTopic, nullptr, nullptr),
                                        "dds_create_topic(nanoteleop/announcement/slave)", params_);
    const bool master = role_ == Role::kMaster;
    const Qos stream = StreamQos(params_);
    const Qos announcement = AnnouncementQos();
    stream_writer_ = Created(dds_create_writer(publisher_.get(), (master ? command_topic_ : feedback_topic_).get(),
                                               stream.get(), nullptr),
                             "dds_create_writer(stream)", params_);
    realtime_ = params_.clock == DdsParams::Clock::kRealtime;
    ListenerPtr listener(realtime_ ? dds_create_listener(this) : nullptr);
    if (realtime_) {
      dds_lset_data_available(listener.get(), master ? &EndpointCore::OnStreamData<nanoteleop_wire_FeedbackFrame>
                                                     : &EndpointCore::OnStreamData<nanoteleop_wire_CommandFrame>);
    }
    stream_reader_ = Created(dds_create_reader(subscriber_.get(), (master ? feedback_topic_ : command_topic_).get(),
                                               stream.get(), listener.get()),
                             "dds_create_reader(stream)", params_);
    announcement_writer_ = Created(
        dds_create_writer(publisher_.get(),
                          (master ? master_announcement_topic_ : slave_announcement_topic_).get(),
                          announcement.get(), nullptr),
        "dds_create_writer(announcement)", params_);
    announcement_reader_ = Created(
        dds_create_reader(subscriber_.get(),
                          (master ? slave_announcement_topic_ : master_announcement_topic_).get(),
                          announcement.get(), nullptr),
        "dds_create_reader(announcement)", params_);
    stream_condition_ = Created(dds_create_readcondition(stream_reader_.get(), DDS_ANY_STATE),
                                "dds_create_readcondition(stream)", params_);
    announcement_condition_ = Created(dds_create_readcondition(announcement_reader_.get(), DDS_ANY_STATE),
                                      "dds_create_readcondition(announcement)", params_);
    stop_guard_ = Created(dds_create_guardcondition(participant_.get()), "dds_create_guardcondition", params_);
    Check(dds_set_status_mask(stream_writer_.get(), DDS_PUBLICATION_MATCHED_STATUS), "dds_set_status_mask(writer)",
          params_);
    Check(dds_set_status_mask(stream_reader_.get(), DDS_SUBSCRIPTION_MATCHED_STATUS),
          "dds_set_status_mask(reader)", params_);
    arrival_guard_ = Created(dds_create_guardcondition(participant_.get()), "dds_create_guardcondition(arrival)",
                             params_);
    frame_waitset_ = Created(dds_create_waitset(participant_.get()), "dds_create_waitset(frames)", params_);
    // Lock step waits for the reader's data; real time for the listener's deposit (the listener takes the data).
    Check(dds_waitset_attach(frame_waitset_.get(), (realtime_ ? arrival_guard_ : stream_condition_).get(), 0),
          "dds_waitset_attach(stream)", params_);
    Check(dds_waitset_attach(frame_waitset_.get(), stop_guard_.get(), 0), "dds_waitset_attach(stop)", params_);
    peer_waitset_ = Created(dds_create_waitset(participant_.get()), "dds_create_waitset(peer)", params_);
    for (const dds_entity_t entity : {announcement_condition_.get(), stream_writer_.get(), stream_reader_.get(),
                                      stop_guard_.get()}) {
      Check(dds_waitset_attach(peer_waitset_.get(), entity, 0), "dds_waitset_attach(peer)", params_);
    }
  }

  // The listener must not run while the members it uses are destroyed: dds_set_listener waits for a callback in
  // progress to return.
  ~EndpointCore() {
    if (realtime_ && stream_reader_.get() > 0) dds_set_listener(stream_reader_.get(), nullptr);
  }
  EndpointCore(const EndpointCore&) = delete;
  EndpointCore& operator=(const EndpointCore&) = delete;

  const DdsParams& params() const noexcept { return params_; }
  Role role() const noexcept { return role_; }
  std::uint64_t incarnation() const noexcept { return incarnation_; }
  ConfigSource config_source() const noexcept { return domain_.source(); }

  Announcement Announce(Announcement own) {
    own.role = std::string(RoleName(role_));
    own.incarnation = incarnation_;
    own.protocol_version = kProtocolVersion;
    own.clock = std::string(ClockName(params_.clock));
    nanoteleop_wire_Announcement sample{};
    ToWire(own, &sample);
    Check(dds_write(announcement_writer_.get(), &sample), "dds_write(announcement)", params_);
    return own;
  }

  WaitStatus WaitForPeer(double timeout_s, Announcement* peer) {
    const Deadline deadline(timeout_s);
    for (;;) {
      if (stop_.load()) return WaitStatus::kStopped;
      TakeAnnouncements();
      if (peer_announcement_ && !(restart_seen_ && peer_announcement_->incarnation == peer_incarnation_) &&
          (!Compatible(*peer_announcement_) || peer_announcement_->state != 0 ||
           StreamsMatchedWith(peer_participant_))) {
        if (peer_announcement_->incarnation != peer_incarnation_) has_returned_ = false;
        peer_incarnation_ = peer_announcement_->incarnation;
        restart_seen_ = false;
        *peer = *peer_announcement_;
        return WaitStatus::kReceived;
      }
      const dds_duration_t remaining = deadline.Remaining();
      if (remaining <= 0) return WaitStatus::kTimeout;
      dds_waitset_wait(peer_waitset_.get(), nullptr, 0, std::min(remaining, kPeerPollInterval));
    }
  }

  template <typename Frame>
  bool Publish(const Frame& frame) noexcept {
    auto* sample = Sample<Frame>();
    const dds_time_t now = dds_time();
    ToWire(frame, sample);
    sample->incarnation = incarnation_;
    sample->source_timestamp_ns = now;
    if (dds_write_ts(stream_writer_.get(), sample, now) != DDS_RETCODE_OK) {
      ++counters_.publish_failures;
      return false;
    }
    ++counters_.frames_sent;
    return true;
  }

  template <typename Frame>
  WaitStatus WaitFrame(std::uint64_t tick, double timeout_s, Frame* out) noexcept {
    if (realtime_) return WaitDeposit(tick, timeout_s, out);
    auto* sample = Sample<Frame>();
    const Deadline deadline(timeout_s);
    for (;;) {
      if (stop_.load()) return WaitStatus::kStopped;
      while (TakeValid(sample)) {
        if (!FromPeer(*sample)) {
          FromWire(*sample, out);
          return WaitStatus::kPeerRestarted;
        }
        if (sample->tick < tick) {
          ++counters_.frames_stale;
          continue;
        }
        Return(*sample, out);
        return sample->tick == tick ? WaitStatus::kReceived : WaitStatus::kUnexpectedTick;
      }
      const dds_duration_t remaining = deadline.Remaining();
      if (remaining <= 0) return WaitStatus::kTimeout;
      dds_waitset_wait(frame_waitset_.get(), nullptr, 0, remaining);
    }
  }

  template <typename Frame>
  WaitStatus TakeNewest(Frame* out, std::int64_t* receipt_ns) noexcept {
    if (stop_.load()) return WaitStatus::kStopped;
    if (realtime_) {
      const WaitStatus status = TakeDeposit(out, receipt_ns);
      return status == WaitStatus::kTimeout ? WaitStatus::kNothingNew : status;
    }
    auto* sample = Sample<Frame>();
    WaitStatus status = WaitStatus::kNothingNew;
    while (TakeValid(sample)) {
      if (!FromPeer(*sample)) {
        FromWire(*sample, out);
        status = WaitStatus::kPeerRestarted;
      } else if (has_returned_ && sample->tick <= last_returned_tick_) {
        ++counters_.frames_stale;
      } else if (status != WaitStatus::kPeerRestarted) {
        Return(*sample, out);
        status = WaitStatus::kReceived;
      }
    }
    return status;
  }

  template <typename Frame>
  void SetReceiveHook(void (*hook)(const Frame& frame, void* context) noexcept, void* context) noexcept {
    hook_context_.store(context, std::memory_order_relaxed);
    Hook<Frame>().store(hook, std::memory_order_release);
  }

  void RequestStop() noexcept {
    stop_.store(true);
    dds_set_guardcondition(stop_guard_.get(), true);
  }
  bool stop_requested() const noexcept { return stop_.load(); }

  // Writer by writer: Cyclone 0.10 does not wait on a publisher (DDS_RETCODE_UNSUPPORTED).
  bool WaitForAcknowledgements(double timeout_s) noexcept {
    const Deadline deadline(timeout_s);
    return dds_wait_for_acks(stream_writer_.get(), deadline.Remaining()) == DDS_RETCODE_OK &&
           dds_wait_for_acks(announcement_writer_.get(), deadline.Remaining()) == DDS_RETCODE_OK;
  }

  EndpointCounters counters() const noexcept {
    EndpointCounters counters = counters_;
    counters.frames_received += deposits_received_.load(std::memory_order_relaxed);
    dds_requested_deadline_missed_status_t status{};
    if (dds_get_requested_deadline_missed_status(stream_reader_.get(), &status) == DDS_RETCODE_OK) {
      counters.deadline_misses = status.total_count;
    }
    return counters;
  }

 private:
  struct ListenerDeleter {
    void operator()(dds_listener_t* listener) const noexcept { dds_delete_listener(listener); }
  };
  using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

  // A frame as the listener left it: the frame and its receipt time (CLOCK_MONOTONIC, ns).
  template <typename Frame>
  struct Deposit {
    Frame frame{};
    std::int64_t receipt_ns = 0;
  };

  template <typename Frame>
  common::LatestValue<Deposit<Frame>>& Mailbox() noexcept {
    if constexpr (std::is_same_v<Frame, CommandFrame>) {
      return command_mailbox_;
    } else {
      static_assert(std::is_same_v<Frame, FeedbackFrame>);
      return feedback_mailbox_;
    }
  }

  // Real time, on Cyclone's thread that delivers the stream's data: takes every valid sample into the mailbox
  // (the newest wins), wakes a WaitFrame, and runs the receive hook. No allocation (the sample is the listener's
  // own, allocated with the core).
  template <typename WireFrame>
  static void OnStreamData(dds_entity_t reader, void* argument) {
    auto* core = static_cast<EndpointCore*>(argument);
    using Frame = std::conditional_t<std::is_same_v<WireFrame, nanoteleop_wire_CommandFrame>, CommandFrame,
                                     FeedbackFrame>;
    WireFrame* sample = core->ListenerSample<WireFrame>();
    void* buffer[1] = {sample};
    dds_sample_info_t info;
    while (dds_take(reader, buffer, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      Deposit<Frame> deposit;
      FromWire(*sample, &deposit.frame);
      deposit.receipt_ns = MonotonicNs();
      core->Mailbox<Frame>().Store(deposit);
      core->deposits_received_.fetch_add(1, std::memory_order_relaxed);
      dds_set_guardcondition(core->arrival_guard_.get(), true);
      if (auto* hook = core->Hook<Frame>().load(std::memory_order_acquire)) {
        hook(deposit.frame, core->hook_context_.load(std::memory_order_relaxed));
      }
    }
  }

  template <typename Frame>
  auto& Hook() noexcept {
    if constexpr (std::is_same_v<Frame, CommandFrame>) {
      return command_hook_;
    } else {
      return feedback_hook_;
    }
  }

  template <typename WireFrame>
  WireFrame* ListenerSample() noexcept {
    if constexpr (std::is_same_v<WireFrame, nanoteleop_wire_CommandFrame>) {
      return &listener_command_sample_;
    } else {
      return &listener_feedback_sample_;
    }
  }

  // Real time: the newest deposit not returned before. kReceived (a later tick of the peer), kPeerRestarted
  // (another incarnation), kUnexpectedTick never; kTimeout when nothing new (TakeNewest says kNothingNew).
  template <typename Frame>
  WaitStatus TakeDeposit(Frame* out, std::int64_t* receipt_ns) noexcept {
    std::uint64_t version = 0;
    const Deposit<Frame> deposit = Mailbox<Frame>().Load(&version);
    if (version == deposits_seen_) return WaitStatus::kTimeout;
    deposits_seen_ = version;
    if (!FromPeer(deposit.frame)) {
      *out = deposit.frame;
      if (receipt_ns != nullptr) *receipt_ns = deposit.receipt_ns;
      return WaitStatus::kPeerRestarted;
    }
    if (has_returned_ && deposit.frame.tick <= last_returned_tick_) {
      ++counters_.frames_stale;
      return WaitStatus::kTimeout;
    }
    *out = deposit.frame;
    if (receipt_ns != nullptr) *receipt_ns = deposit.receipt_ns;
    has_returned_ = true;
    last_returned_tick_ = deposit.frame.tick;
    return WaitStatus::kReceived;
  }

  // Real time WaitFrame: the newest deposit of `tick` or later, waiting on the listener's guard condition. An
  // earlier tick is dropped (frames_stale), as in lock step.
  template <typename Frame>
  WaitStatus WaitDeposit(std::uint64_t tick, double timeout_s, Frame* out) noexcept {
    const Deadline deadline(timeout_s);
    for (;;) {
      if (stop_.load()) return WaitStatus::kStopped;
      bool triggered = false;
      dds_take_guardcondition(arrival_guard_.get(), &triggered);
      std::uint64_t version = 0;
      const Deposit<Frame> deposit = Mailbox<Frame>().Load(&version);
      if (version != deposits_seen_) {
        deposits_seen_ = version;
        if (!FromPeer(deposit.frame)) {
          *out = deposit.frame;
          return WaitStatus::kPeerRestarted;
        }
        if (deposit.frame.tick >= tick) {
          *out = deposit.frame;
          has_returned_ = true;
          last_returned_tick_ = deposit.frame.tick;
          return deposit.frame.tick == tick ? WaitStatus::kReceived : WaitStatus::kUnexpectedTick;
        }
        ++counters_.frames_stale;
      }
      const dds_duration_t remaining = deadline.Remaining();
      if (remaining <= 0) return WaitStatus::kTimeout;
      dds_waitset_wait(frame_waitset_.get(), nullptr, 0, remaining);
    }
  }

  template <typename Frame>
  auto* Sample() noexcept {
    if constexpr (std::is_same_v<Frame, CommandFrame>) {
      return &command_sample_;
    } else {
      static_assert(std::is_same_v<Frame, FeedbackFrame>);
      return &feedback_sample_;
    }
  }

  // Takes the next valid sample of the stream into `*sample` (invalid ones, such as a writer's disposal, are
  // dropped). false when none is left.
  template <typename WireFrame>
  bool TakeValid(WireFrame* sample) noexcept {
    void* buffer[1] = {sample};
    dds_sample_info_t info;
    while (dds_take(stream_reader_.get(), buffer, &info, 1, 1) > 0) {
      if (info.valid_data) {
        ++counters_.frames_received;
        return true;
      }
    }
    return false;
  }

  // True when `sample` is from the peer's incarnation (the first frame's before any WaitForPeer); otherwise marks
  // the restart for WaitForPeer.
  template <typename WireFrame>
  bool FromPeer(const WireFrame& sample) noexcept {
    if (peer_incarnation_ == 0) peer_incarnation_ = sample.incarnation;
    if (sample.incarnation == peer_incarnation_) return true;
    restart_seen_ = true;
    return false;
  }

  template <typename WireFrame, typename Frame>
  void Return(const WireFrame& sample, Frame* out) noexcept {
    FromWire(sample, out);
    has_returned_ = true;
    last_returned_tick_ = sample.tick;
  }

  // A peer whose streams cannot or must not match ours is reported at once, for the caller to refuse.
  bool Compatible(const Announcement& peer) const noexcept {
    return peer.protocol_version == kProtocolVersion && peer.clock == ClockName(params_.clock);
  }

  // Keeps the newest valid announcement of the peer and the participant that wrote it.
  void TakeAnnouncements() {
    for (;;) {
      void* buffer[1] = {nullptr};
      dds_sample_info_t info;
      const dds_return_t n = dds_take(announcement_reader_.get(), buffer, &info, 1, 1);
      if (n <= 0) return;
      if (info.valid_data) {
        Announcement announcement;
        FromWire(*static_cast<const nanoteleop_wire_Announcement*>(buffer[0]), &announcement);
        dds_builtintopic_endpoint_t* writer =
            dds_get_matched_publication_data(announcement_reader_.get(), info.publication_handle);
        if (writer != nullptr) {
          peer_participant_ = writer->participant_key;
          dds_builtintopic_free_endpoint(writer);
          peer_announcement_ = std::move(announcement);
        }
      }
      dds_return_loan(announcement_reader_.get(), buffer, n);
    }
  }

  // True when the stream writer has matched a reader, and the stream reader a writer, of `participant`. Reading
  // the matched statuses also resets their trigger in the peer waitset.
  bool StreamsMatchedWith(const dds_guid_t& participant) {
    dds_publication_matched_status_t publication{};
    dds_subscription_matched_status_t subscription{};
    dds_get_publication_matched_status(stream_writer_.get(), &publication);
    dds_get_subscription_matched_status(stream_reader_.get(), &subscription);
    return MatchedWith(stream_writer_.get(), participant, dds_get_matched_subscriptions,
                       dds_get_matched_subscription_data) &&
           MatchedWith(stream_reader_.get(), participant, dds_get_matched_publications,
                       dds_get_matched_publication_data);
  }

  const DdsParams params_;
  const Role role_;
  const std::uint64_t incarnation_;
  // Real time: what the stream's listener deposits, and its own C samples. Declared before the entities, so they
  // outlive every callback.
  bool realtime_ = false;
  common::LatestValue<Deposit<CommandFrame>> command_mailbox_;
  common::LatestValue<Deposit<FeedbackFrame>> feedback_mailbox_;
  nanoteleop_wire_CommandFrame listener_command_sample_{};
  nanoteleop_wire_FeedbackFrame listener_feedback_sample_{};
  std::atomic<std::uint64_t> deposits_received_{0};
  std::atomic<void (*)(const CommandFrame&, void*) noexcept> command_hook_{nullptr};
  std::atomic<void (*)(const FeedbackFrame&, void*) noexcept> feedback_hook_{nullptr};
  std::atomic<void*> hook_context_{nullptr};
  std::uint64_t deposits_seen_ = 0;  // the mailbox version the tick thread last looked at
  internal::DomainReference domain_;
  DdsEntity participant_;
  DdsEntity publisher_;
  DdsEntity subscriber_;
  DdsEntity command_topic_;
  DdsEntity feedback_topic_;
  DdsEntity master_announcement_topic_;
  DdsEntity slave_announcement_topic_;
  DdsEntity stream_writer_;
  DdsEntity stream_reader_;
  DdsEntity announcement_writer_;
  DdsEntity announcement_reader_;
  DdsEntity stream_condition_;
  DdsEntity announcement_condition_;
  DdsEntity stop_guard_;
  DdsEntity arrival_guard_;
  DdsEntity frame_waitset_;
  DdsEntity peer_waitset_;

  // The C samples of the two streams, allocated once: one is written, the other taken into.
  nanoteleop_wire_CommandFrame command_sample_{};
  nanoteleop_wire_FeedbackFrame feedback_sample_{};

  std::atomic<bool> stop_{false};
  std::uint64_t peer_incarnation_ = 0;  // 0: not known yet
  bool restart_seen_ = false;           // a frame of another incarnation arrived since the last WaitForPeer
  bool has_returned_ = false;           // a frame of the peer was returned (last_returned_tick_ is valid)
  std::uint64_t last_returned_tick_ = 0;
  std::optional<Announcement> peer_announcement_;
  dds_guid_t peer_participant_{};
  EndpointCounters counters_;
};

}  // namespace internal

template <typename Sent, typename Received>
Endpoint<Sent, Received>::Endpoint(const DdsParams& params)
    : core_(std::make_unique<internal::EndpointCore>(
          params, std::is_same_v<Sent, CommandFrame> ? Role::kMaster : Role::kSlave)) {}

template <typename Sent, typename Received>
Endpoint<Sent, Received>::~Endpoint() = default;
template <typename Sent, typename Received>
Endpoint<Sent, Received>::Endpoint(Endpoint&&) noexcept = default;
template <typename Sent, typename Received>
Endpoint<Sent, Received>& Endpoint<Sent, Received>::operator=(Endpoint&&) noexcept = default;

template <typename Sent, typename Received>
Role Endpoint<Sent, Received>::role() const noexcept {
  return core_->role();
}
template <typename Sent, typename Received>
std::uint64_t Endpoint<Sent, Received>::incarnation() const noexcept {
  return core_->incarnation();
}
template <typename Sent, typename Received>
ConfigSource Endpoint<Sent, Received>::config_source() const noexcept {
  return core_->config_source();
}
template <typename Sent, typename Received>
const DdsParams& Endpoint<Sent, Received>::params() const noexcept {
  return core_->params();
}
template <typename Sent, typename Received>
Announcement Endpoint<Sent, Received>::Announce(Announcement own) {
  return core_->Announce(std::move(own));
}
template <typename Sent, typename Received>
WaitStatus Endpoint<Sent, Received>::WaitForPeer(double timeout_s, Announcement* peer) {
  return core_->WaitForPeer(timeout_s, peer);
}
template <typename Sent, typename Received>
bool Endpoint<Sent, Received>::Publish(const Sent& frame) noexcept {
  return core_->Publish(frame);
}
template <typename Sent, typename Received>
WaitStatus Endpoint<Sent, Received>::WaitFrame(std::uint64_t tick, double timeout_s, Received* out) noexcept {
  return core_->WaitFrame(tick, timeout_s, out);
}
template <typename Sent, typename Received>
WaitStatus Endpoint<Sent, Received>::TakeNewest(Received* out, std::int64_t* receipt_ns) noexcept {
  return core_->TakeNewest(out, receipt_ns);
}
template <typename Sent, typename Received>
void Endpoint<Sent, Received>::SetReceiveHook(ReceiveHook hook, void* context) noexcept {
  core_->SetReceiveHook<Received>(hook, context);
}
template <typename Sent, typename Received>
void Endpoint<Sent, Received>::RequestStop() noexcept {
  core_->RequestStop();
}
template <typename Sent, typename Received>
bool Endpoint<Sent, Received>::stop_requested() const noexcept {
  return core_->stop_requested();
}
template <typename Sent, typename Received>
bool Endpoint<Sent, Received>::WaitForAcknowledgements(double timeout_s) noexcept {
  return core_->WaitForAcknowledgements(timeout_s);
}
template <typename Sent, typename Received>
EndpointCounters Endpoint<Sent, Received>::counters() const noexcept {
  return core_->counters();
}

template class Endpoint<CommandFrame, FeedbackFrame>;
template class Endpoint<FeedbackFrame, CommandFrame>;

}  // namespace nanoteleop::teleop_dds
