#include "teleop/link_emulator.h"

#include <algorithm>
#include <string>

#include "common/error.h"
#include "common/validation.h"

namespace nanoteleop::teleop {

bool LinkDirectionParams::perfect() const noexcept {
  return delay_s == 0.0 && jitter_s == 0.0 && loss_probability == 0.0 && reorder_probability == 0.0 &&
         duplicate_probability == 0.0 && outages.empty();
}

void LinkDirectionParams::ValidateOrThrow(std::string_view name) const {
  const common::Validator v(name);
  v.NonNegative("delay_s", delay_s, "s");
  v.NonNegative("jitter_s", jitter_s, "s");
  v.Require(jitter_s <= delay_s, "jitter_s", jitter_s, "s",
            "<= delay_s (" + common::FormatQuantity(delay_s, "s") + "): a delay cannot be negative");
  v.InHalfOpenRange("loss_probability", loss_probability, "", 0.0, 1.0);
  v.Finite("loss_burst_length", loss_burst_length, "");
  v.Require(loss_burst_length >= 1.0, "loss_burst_length", loss_burst_length, "", ">= 1 (messages per burst)");
  v.Require(internal::GoodToBad(loss_probability, loss_burst_length) <= 1.0, "loss_burst_length", loss_burst_length,
            "",
            "large enough for the loss probability: p/(L(1 - p)) must be <= 1, i.e. L >= p/(1 - p) = " +
                common::FormatQuantity(loss_probability / (1.0 - loss_probability), ""));
  v.InClosedRange("reorder_probability", reorder_probability, "", 0.0, 1.0);
  v.InClosedRange("duplicate_probability", duplicate_probability, "", 0.0, 1.0);
  v.Require(outages.size() <= kMaxLinkOutages, "outages", static_cast<double>(outages.size()), "intervals",
            "<= " + std::to_string(kMaxLinkOutages) + " (a longer schedule is a loss process: use loss_probability and "
            "loss_burst_length)");
  for (std::size_t i = 0; i < outages.size(); ++i) {
    const std::string index = "outages[" + std::to_string(i) + "]";
    v.NonNegative(index + ".start_s", outages[i].start_s, "s");
    v.Positive(index + ".duration_s", outages[i].duration_s, "s");
  }
}

void LinkParams::ValidateOrThrow(std::string_view name) const {
  command.ValidateOrThrow(std::string(name) + ".command");
  feedback.ValidateOrThrow(std::string(name) + ".feedback");
}

namespace internal {

std::vector<OutageInterval> MergeOutages(const std::vector<LinkOutage>& outages) {
  std::vector<OutageInterval> sorted;
  sorted.reserve(outages.size());
  for (const LinkOutage& o : outages) sorted.push_back({o.start_s, o.start_s + o.duration_s});
  std::sort(sorted.begin(), sorted.end(),
            [](const OutageInterval& a, const OutageInterval& b) { return a.start_s < b.start_s; });
  std::vector<OutageInterval> merged;
  merged.reserve(sorted.size());
  for (const OutageInterval& interval : sorted) {
    if (!merged.empty() && interval.start_s <= merged.back().end_s) {
      merged.back().end_s = std::max(merged.back().end_s, interval.end_s);
    } else {
      merged.push_back(interval);
    }
  }
  return merged;
}

bool InMergedOutage(const std::vector<OutageInterval>& merged, double t) noexcept {
  const auto after = std::upper_bound(merged.begin(), merged.end(), t,
                                      [](double time, const OutageInterval& o) { return time < o.start_s; });
  return after != merged.begin() && t < (after - 1)->end_s;
}

std::size_t InFlightCapacity(const LinkDirectionParams& params, double max_send_rate_hz, std::string_view name) {
  const common::Validator v(name);
  v.Positive("max_send_rate_hz", max_send_rate_hz, "Hz");
  const double per_send = std::ceil((params.delay_s + params.jitter_s) * max_send_rate_hz) + 2.0;
  // A store beyond 2^24 messages means a delay of hours at kHz rates: refuse it rather than reserve gigabytes.
  constexpr double kMaxInFlight = 16777216.0;
  v.Require(2.0 * per_send <= kMaxInFlight, "delay_s", params.delay_s, "s",
            "small enough that the messages in flight fit in 2^24 slots at " +
                common::FormatQuantity(max_send_rate_hz, "Hz"));
  return static_cast<std::size_t>(2.0 * per_send);
}

}  // namespace internal

EmulatedMasterSideTransport::EmulatedMasterSideTransport(MasterSideTransport& inner,
                                                         const LinkDirectionParams& command, double command_rate_hz,
                                                         const Clock& clock)
    : inner_(inner), clock_(clock), channel_(command, command_rate_hz, "link.command") {}

void EmulatedMasterSideTransport::Pump() noexcept {
  channel_.Pump(clock_.NowSeconds(), [this](const MasterCommand& command) { inner_.SendCommand(command); });
}

bool EmulatedMasterSideTransport::SendCommand(const MasterCommand& command) noexcept {
  channel_.Send(command, clock_.NowSeconds());
  Pump();
  return true;  // accepted; what happens in flight is the link's (as on a real network)
}

bool EmulatedMasterSideTransport::ReceiveLatestFeedback(SlaveFeedback* out) noexcept {
  Pump();
  return inner_.ReceiveLatestFeedback(out);
}

EmulatedSlaveSideTransport::EmulatedSlaveSideTransport(SlaveSideTransport& inner,
                                                       const LinkDirectionParams& feedback, double feedback_rate_hz,
                                                       const Clock& clock)
    : inner_(inner), clock_(clock), channel_(feedback, feedback_rate_hz, "link.feedback") {}

void EmulatedSlaveSideTransport::Pump() noexcept {
  channel_.Pump(clock_.NowSeconds(), [this](const SlaveFeedback& feedback) { inner_.SendFeedback(feedback); });
}

bool EmulatedSlaveSideTransport::SendFeedback(const SlaveFeedback& feedback) noexcept {
  channel_.Send(feedback, clock_.NowSeconds());
  Pump();
  return true;
}

bool EmulatedSlaveSideTransport::ReceiveLatestCommand(MasterCommand* out) noexcept {
  Pump();
  return inner_.ReceiveLatestCommand(out);
}

EmulatedInProcessLink::EmulatedInProcessLink(const LinkParams& params, double master_rate_hz, double slave_rate_hz,
                                             const Clock& clock)
    : inner_(InProcessLinkParams{}),
      master_(inner_.master_side(), params.command, master_rate_hz, clock),
      slave_(inner_.slave_side(), params.feedback, slave_rate_hz, clock) {}

bool EmulatedInProcessLink::MasterEnd::SendCommand(const MasterCommand& command) noexcept {
  link_->slave_.Pump();
  return link_->master_.SendCommand(command);
}

bool EmulatedInProcessLink::MasterEnd::ReceiveLatestFeedback(SlaveFeedback* out) noexcept {
  link_->slave_.Pump();
  return link_->master_.ReceiveLatestFeedback(out);
}

bool EmulatedInProcessLink::SlaveEnd::SendFeedback(const SlaveFeedback& feedback) noexcept {
  link_->master_.Pump();
  return link_->slave_.SendFeedback(feedback);
}

bool EmulatedInProcessLink::SlaveEnd::ReceiveLatestCommand(MasterCommand* out) noexcept {
  link_->master_.Pump();
  return link_->slave_.ReceiveLatestCommand(out);
}

}  // namespace nanoteleop::teleop
