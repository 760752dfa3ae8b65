#include "distributed/master_connection.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <thread>

#include "assembly/ros2_setup.h"
#include "common/quantity.h"
#include "distributed/session_frames.h"

namespace nanoteleop::distributed {

namespace {

using teleop_dds::WaitStatus;

// The slave of the session, in the slave process, seen through the master's endpoint.
class RemoteSlavePeer final : public session::SlavePeer {
 public:
  RemoteSlavePeer(std::shared_ptr<MasterConnection> connection, teleop::SlaveSideTransport* link_end,
                  double loop_rate_hz)
      : connection_(std::move(connection)),
        link_end_(link_end),
        timeout_s_(connection_->setup().lockstep_timeout_s),
        realtime_(connection_->options().clock == teleop_dds::DdsParams::Clock::kRealtime),
        period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / loop_rate_hz))),
        record_(connection_->slave_announcement().initial_record) {}

  ~RemoteSlavePeer() override {
    teleop_dds::CommandFrame end{};
    end.tick = ticks_;
    end.master_state = kMasterSessionEnd;
    connection_->endpoint().Publish(end);
    connection_->endpoint().WaitForAcknowledgements(1.0);
  }

  void Tick() noexcept override {
    if (realtime_) {
      TickRealtime();
      return;
    }
    if (lost_) return;  // the record keeps kSlaveLinkLost and its reason; the run loop stops on it
    teleop_dds::CommandFrame frame{};
    frame.tick = ticks_;
    frame.has_command = link_end_->ReceiveLatestCommand(&frame.command);
    teleop_dds::MasterEndpoint& endpoint = connection_->endpoint();
    if (!endpoint.Publish(frame)) {
      Lose("the command frame of tick %" PRIu64 " could not be published (DDS refused the write)");
      return;
    }
    const WaitStatus status = WaitInSlices(timeout_s_, connection_->options().stop, [&](double slice) {
      return endpoint.WaitFrame(ticks_, slice, &reply_);
    });
    switch (status) {
      case WaitStatus::kReceived:
        record_ = reply_.record;
        if (reply_.has_feedback) link_end_->SendFeedback(record_.feedback);
        ++ticks_;
        return;
      case WaitStatus::kTimeout:
        Lose("link lost: no frame of slave tick %" PRIu64 " within dds.lockstep_timeout (%g s)", timeout_s_);
        return;
      case WaitStatus::kPeerRestarted:
        Lose("the slave restarted (a new process) at tick %" PRIu64 ": a lock-step run cannot continue");
        return;
      case WaitStatus::kUnexpectedTick:
        if (reply_.record.slave_status == session::kSlaveLinkLost) {
          // A slave that stops publishes its reason at once; with a depth of 1 it may replace its last answer.
          record_ = reply_.record;
          lost_ = true;
          return;
        }
        Lose("the slave is out of step at tick %" PRIu64 " (it answered a later tick)");
        return;
      case WaitStatus::kStopped:
      case WaitStatus::kNothingNew:
        Lose("stopped while waiting for slave tick %" PRIu64);
        return;
    }
  }

  const session::SlaveTickRecord& record() const noexcept override { return record_; }

  session::PeerLinkCounters link_counters() const noexcept override {
    const teleop_dds::EndpointCounters c = connection_->endpoint().counters();
    session::PeerLinkCounters counters = counters_;
    counters.frames_sent = c.frames_sent;
    counters.frames_received = c.frames_received;
    counters.deadline_misses = c.deadline_misses;
    return counters;
  }
  std::string_view clock() const noexcept override {
    return teleop_dds::ClockName(connection_->options().clock);
  }

 private:
  using Clock = std::chrono::steady_clock;

  // Real time, tick n: send the command the link delivered, take the newest slave frame (if any) into the link —
  // the master side's watchdog then sees a slave that went quiet or restarted (docs/safety.md) — and wait for the
  // end of the period, counting an overrun when the tick ended after it.
  void TickRealtime() noexcept {
    if (ticks_ == 0) start_ = Clock::now();
    teleop_dds::CommandFrame frame{};
    frame.tick = ticks_;
    frame.has_command = link_end_->ReceiveLatestCommand(&frame.command);
    teleop_dds::MasterEndpoint& endpoint = connection_->endpoint();
    endpoint.Publish(frame);
    const WaitStatus status = endpoint.TakeNewest(&reply_);
    if (status == WaitStatus::kReceived || status == WaitStatus::kPeerRestarted) {
      if (status == WaitStatus::kPeerRestarted) Rejoin();
      record_ = reply_.record;  // a slave's own failure (slave_status) ends the run with its message, as in process
      if (reply_.has_feedback) link_end_->SendFeedback(record_.feedback);
    }
    ++ticks_;
    if (connection_->options().caller_paces) return;
    const Clock::time_point end_of_period = start_ + period_ * static_cast<long>(ticks_);
    const Clock::time_point now = Clock::now();
    if (now > end_of_period) {
      ++counters_.overruns;
      counters_.max_lateness_s =
          std::max(counters_.max_lateness_s, std::chrono::duration<double>(now - end_of_period).count());
      return;
    }
    std::this_thread::sleep_until(end_of_period);
  }

  // A slave process that started again: accept its stream (the endpoint re-joins on its announcement); the safety
  // gate, which sees the new incarnation in its feedback, keeps the force off until the operator re-enables. Runs
  // once per restart, so it may allocate (the announcement's strings).
  void Rejoin() noexcept {
    try {
      teleop_dds::Announcement announcement;
      if (connection_->endpoint().WaitForPeer(0.0, &announcement) == WaitStatus::kReceived) {
        ++counters_.peer_restarts;
      }
    } catch (...) {
      // Allocation failed: the next frame of the new slave tries again.
    }
  }
  template <typename... Args>
  void Lose(const char* format, Args... args) noexcept {
    char message[session::kSlaveFailureMessageBytes];
    std::snprintf(message, sizeof message, format, ticks_, args...);
    record_.slave_status = session::kSlaveLinkLost;
    session::SetFailureMessage(message, &record_);
    lost_ = true;
  }

  std::shared_ptr<MasterConnection> connection_;
  teleop::SlaveSideTransport* link_end_;
  const double timeout_s_;
  const bool realtime_;
  const Clock::duration period_;
  Clock::time_point start_{};
  session::PeerLinkCounters counters_{};
  session::SlaveTickRecord record_;
  teleop_dds::FeedbackFrame reply_{};
  std::uint64_t ticks_ = 0;
  bool lost_ = false;
};

}  // namespace

teleop_dds::DdsParams MakeDdsParams(const assembly::DistributedSetup& setup, teleop_dds::DdsParams::Clock clock) {
  teleop_dds::DdsParams params;
  params.domain_id = setup.domain_id;
  params.partition = setup.partition;
  params.clock = clock;
  return params;
}

std::string CheckPeer(const teleop_dds::Announcement& own, const teleop_dds::Announcement& peer,
                      std::string_view who) {
  const std::string prefix = std::string(who) + " (" + peer.role + ", session '" + peer.session + "') ";
  if (peer.protocol_version != own.protocol_version) {
    return prefix + "speaks protocol " + std::to_string(peer.protocol_version) + ", this process " +
           std::to_string(own.protocol_version) + ": run the same nanoteleop version on both sides";
  }
  if (peer.clock != own.clock) {
    return prefix + "runs the " + peer.clock + " clock, this process " + own.clock + ": run both on the same clock";
  }
  const std::vector<std::string> differing =
      assembly::DifferingScenarioKeys(own.scenario_text, peer.scenario_text);
  if (differing.empty()) return "";
  std::string text = prefix + "runs another scenario (" + std::to_string(differing.size()) + " differing key" +
                     (differing.size() == 1 ? "" : "s") + "): ";
  for (std::size_t i = 0; i < differing.size(); ++i) text += (i ? "; " : "") + differing[i];
  return text;
}

MasterConnection::MasterConnection(const assembly::DistributedSetup& setup, const ConnectOptions& options)
    : setup_(setup), options_(options), endpoint_(MakeDdsParams(setup, options.clock)) {}

std::unique_ptr<teleop_dds::Ros2Topics> MakeRos2Topics(const config::Scenario& scenario,
                                                       const assembly::DistributedSetup& setup) {
  const assembly::Ros2Setup ros2 = assembly::BuildRos2Setup(scenario);
  if (!ros2.enabled) return nullptr;
  teleop_dds::Ros2TopicParams params;
  params.domain_id = setup.domain_id;
  params.topics = ros2.topics;
  return std::make_unique<teleop_dds::Ros2Topics>(params);
}

void MasterConnection::PublishRos2(const session::SessionSample& sample) noexcept {
  if (ros2_ != nullptr) ros2_->PublishHandleWrench(sample.time_s, sample.f_H_M);
}

std::shared_ptr<MasterConnection> MasterConnection::Connect(const config::Scenario& scenario,
                                                            const ConnectOptions& options) {
  const assembly::DistributedSetup setup = assembly::BuildDistributedSetup(scenario);
  auto connection = std::make_shared<MasterConnection>(setup, options);
  connection->ros2_ = MakeRos2Topics(scenario, setup);
  teleop_dds::Announcement own;
  own.session = scenario.GetText("experiment.name");
  own.scenario_text = assembly::ScenarioExchangeText(scenario);
  own = connection->endpoint_.Announce(std::move(own));
  const WaitStatus status = WaitInSlices(setup.discovery_timeout_s, options.stop, [&](double slice) {
    return connection->endpoint_.WaitForPeer(slice, &connection->slave_);
  });
  const std::string where = "domain " + std::to_string(setup.domain_id) + ", partition '" + setup.partition + "'";
  if (status == WaitStatus::kStopped) throw common::Error("stopped while waiting for the slave on " + where);
  if (status != WaitStatus::kReceived) {
    scenario.Fail("dds.discovery_timeout",
                  "passed with no slave on " + where + " (start `nanoteleop slave` with the same scenario; a slave "
                  "on another domain or partition is not seen)");
  }
  const teleop_dds::Announcement& slave = connection->slave_;
  if (slave.state == kAnnouncedRefused || !slave.has_initial_record) {
    const std::string why = CheckPeer(own, slave, "the slave");
    throw config::ScenarioError("the slave on " + where + " refused this master" + (why.empty() ? "" : ": " + why));
  }
  const std::string why = CheckPeer(own, slave, "the slave");
  if (!why.empty()) {
    RefuseAndLinger(connection->endpoint_, own, 2.0);
    throw config::ScenarioError(why);
  }
  return connection;
}

session::SlavePeerFactory MasterConnection::MakeSlavePeerFactory() {
  std::shared_ptr<MasterConnection> self = shared_from_this();
  return [self](const session::SessionParams& params,
                teleop::SlaveSideTransport* link_end) -> std::unique_ptr<session::SlavePeer> {
    return std::make_unique<RemoteSlavePeer>(self, link_end, params.loop_rate_hz);
  };
}

}  // namespace nanoteleop::distributed
