#include "teleop/link_emulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "common/error.h"

namespace nanoteleop::teleop {
namespace {

constexpr double kRate_Hz = 1000.0;
constexpr double kPeriod_s = 1.0 / kRate_Hz;

SlaveFeedback Feedback(std::uint64_t sequence, double t) {
  SlaveFeedback f;
  f.sequence = sequence;
  f.timestamp_s = t;
  return f;
}

// Sends one message per tick at t = n·period and pumps at every tick; returns (tick, sequence) of each delivery.
std::vector<std::pair<std::uint64_t, std::uint64_t>> Schedule(EmulatedChannel<SlaveFeedback>& channel,
                                                             std::uint64_t ticks) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> deliveries;
  for (std::uint64_t n = 0; n < ticks; ++n) {
    const double t = static_cast<double>(n) * kPeriod_s;
    channel.Send(Feedback(n, t), t);
    channel.Pump(t, [&](const SlaveFeedback& f) { deliveries.emplace_back(n, f.sequence); });
  }
  return deliveries;
}

// sent + copies = what left the store (forwarded, stale) + what never entered (lost, overflow) + what is still in it.
void ExpectConserved(const LinkDirectionStats& s) {
  EXPECT_EQ(s.sent + s.duplicated, s.lost + s.lost_outage + s.overflow + s.forwarded + s.stale + s.in_flight);
}

TEST(EmulatedChannel, PerfectLinkForwardsEverySendAtOnce) {
  EmulatedChannel<SlaveFeedback> channel(LinkDirectionParams{}, kRate_Hz);
  const auto deliveries = Schedule(channel, 100);
  ASSERT_EQ(deliveries.size(), 100u);
  for (const auto& [tick, sequence] : deliveries) EXPECT_EQ(tick, sequence);
  ExpectConserved(channel.stats());
}

TEST(EmulatedChannel, WholeTickDelayIsExactlyThatManyTicks) {
  // 0.1 s at 1 kHz is 100 ticks; n·1e-3 + 0.1 is not always exactly (n + 100)·1e-3 in binary, which the 1 ns
  // arrival tolerance absorbs.
  LinkDirectionParams params;
  params.delay_s = 0.1;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const auto deliveries = Schedule(channel, 1000);
  ASSERT_EQ(deliveries.size(), 900u);
  for (const auto& [tick, sequence] : deliveries) EXPECT_EQ(tick, sequence + 100) << sequence;
  EXPECT_EQ(channel.stats().in_flight, 100u);
  ExpectConserved(channel.stats());
}

TEST(EmulatedChannel, SameSeedSameScheduleBitForBitOtherSeedDiffers) {
  LinkDirectionParams params;
  params.delay_s = 0.02;
  params.jitter_s = 0.005;
  params.loss_probability = 0.1;
  params.loss_burst_length = 3.0;
  params.reorder_probability = 0.05;
  params.duplicate_probability = 0.05;
  params.seed = 99;
  EmulatedChannel<SlaveFeedback> a(params, kRate_Hz), b(params, kRate_Hz);
  params.seed = 100;
  EmulatedChannel<SlaveFeedback> c(params, kRate_Hz);
  const auto schedule_a = Schedule(a, 5000);
  EXPECT_EQ(schedule_a, Schedule(b, 5000));
  EXPECT_NE(schedule_a, Schedule(c, 5000));
  ExpectConserved(a.stats());
}

TEST(EmulatedChannel, DeliveriesNeverGoBackInSequence) {
  // Jitter of ±8 ticks reorders heavily; the latest-value link drops what is overtaken.
  LinkDirectionParams params;
  params.delay_s = 0.05;
  params.jitter_s = 0.008;
  params.reorder_probability = 0.1;
  params.duplicate_probability = 0.2;
  params.seed = 7;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const auto deliveries = Schedule(channel, 20000);
  for (std::size_t i = 1; i < deliveries.size(); ++i) {
    EXPECT_GT(deliveries[i].second, deliveries[i - 1].second) << i;
  }
  EXPECT_GT(channel.stats().stale, 0u);
  ExpectConserved(channel.stats());
}

// Loss rate and mean burst length of a long seeded run against the set values, within 3 σ. For the two-state chain
// the variance of the loss fraction over N sends is p(1 − p)/N · (1 + λ)/(1 − λ), λ = 1 − P(G→B) − P(B→G) its second
// eigenvalue (a Markov chain's lag-k autocorrelation is λ^k); a burst is geometric with mean L and variance
// L(L − 1), so the mean of B bursts has σ = √(L(L − 1)/B).
void ExpectLossStatistics(double p, double burst, std::uint64_t seed) {
  LinkDirectionParams params;
  params.loss_probability = p;
  params.loss_burst_length = burst;
  params.seed = seed;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const std::uint64_t n = 400000;
  std::vector<bool> lost(n, true);
  for (std::uint64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kPeriod_s;
    channel.Send(Feedback(i, t), t);
    channel.Pump(t, [&](const SlaveFeedback& f) { lost[f.sequence] = false; });
  }
  std::uint64_t losses = 0, bursts = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    if (!lost[i]) continue;
    ++losses;
    if (i == 0 || !lost[i - 1]) ++bursts;
  }
  EXPECT_EQ(losses, channel.stats().lost);
  const double g = internal::GoodToBad(p, burst), b = internal::BadToGood(burst);
  const double lambda = burst > 1.0 ? 1.0 - g - b : 0.0;
  const double sigma_p = std::sqrt(p * (1.0 - p) / static_cast<double>(n) * (1.0 + lambda) / (1.0 - lambda));
  EXPECT_NEAR(static_cast<double>(losses) / static_cast<double>(n), p, 3.0 * sigma_p) << p << " " << burst;
  // Independent losses have bursts of mean 1/(1 − p) (a run continues with probability p).
  const double expected_burst = burst > 1.0 ? burst : 1.0 / (1.0 - p);
  const double variance_burst = expected_burst * (expected_burst - 1.0);
  const double mean_burst = static_cast<double>(losses) / static_cast<double>(bursts);
  EXPECT_NEAR(mean_burst, expected_burst, 3.0 * std::sqrt(variance_burst / static_cast<double>(bursts)))
      << p << " " << burst;
}

TEST(EmulatedChannel, BernoulliLossRateAndBurstLength) { ExpectLossStatistics(0.07, 1.0, 3); }
TEST(EmulatedChannel, GilbertElliottLossRateAndBurstLength) {
  ExpectLossStatistics(0.15, 4.0, 11);
  ExpectLossStatistics(0.02, 12.0, 12);
}

TEST(EmulatedChannel, MeanDelayAndSpreadOfJitter) {
  // Jitter ±0.4 ms < half a period: no message overtakes another, so every one is forwarded. Pumping at 100 kHz
  // resolves each arrival to within 10 µs (it is seen at the first pump at or after it).
  LinkDirectionParams params;
  params.delay_s = 0.03;
  params.jitter_s = 4e-4;
  params.seed = 5;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const int sends = 20000, pumps_per_send = 100;
  double sum = 0.0, sum_squares = 0.0;
  int seen = 0;
  for (int i = 0; i < sends + 100; ++i) {
    for (int k = 0; k < pumps_per_send; ++k) {
      const double t = (i + k / static_cast<double>(pumps_per_send)) * kPeriod_s;
      if (k == 0 && i < sends) channel.Send(Feedback(static_cast<std::uint64_t>(i), t), t);
      channel.Pump(t, [&](const SlaveFeedback& f) {
        const double age = t - f.timestamp_s;
        sum += age;
        sum_squares += age * age;
        ++seen;
      });
    }
  }
  ASSERT_EQ(seen, sends);
  const double mean = sum / seen;
  const double sigma_uniform = params.jitter_s / std::sqrt(3.0);
  const double resolution = kPeriod_s / pumps_per_send;
  // The seen age exceeds the true delay by [0, resolution).
  EXPECT_GT(mean, params.delay_s - 3.0 * sigma_uniform / std::sqrt(sends));
  EXPECT_LT(mean, params.delay_s + resolution + 3.0 * sigma_uniform / std::sqrt(sends));
  const double spread = std::sqrt(sum_squares / seen - mean * mean);
  EXPECT_NEAR(spread, sigma_uniform, 0.05 * sigma_uniform);  // 20000 samples: σ of the sample σ ≈ 0.5 %
}

TEST(EmulatedChannel, ReorderAndDuplicateRates) {
  LinkDirectionParams params;
  params.delay_s = 0.01;
  params.reorder_probability = 0.08;
  params.duplicate_probability = 0.25;
  params.seed = 21;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const std::uint64_t n = 100000;
  Schedule(channel, n);
  const auto rate_ok = [&](std::uint64_t count, double probability) {
    const double sigma = std::sqrt(probability * (1.0 - probability) / static_cast<double>(n));
    return std::abs(static_cast<double>(count) / static_cast<double>(n) - probability) < 3.0 * sigma;
  };
  EXPECT_TRUE(rate_ok(channel.stats().reordered, 0.08)) << channel.stats().reordered;
  EXPECT_TRUE(rate_ok(channel.stats().duplicated, 0.25)) << channel.stats().duplicated;
  ExpectConserved(channel.stats());
}

TEST(EmulatedChannel, DuplicateWithoutJitterArrivesStale) {
  LinkDirectionParams params;
  params.delay_s = 0.005;
  params.duplicate_probability = 1.0;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const auto deliveries = Schedule(channel, 200);
  EXPECT_EQ(deliveries.size(), 195u);
  EXPECT_EQ(channel.stats().stale, 195u);  // each copy arrives with its original, after it
}

TEST(EmulatedChannel, OutageLosesExactlyItsSends) {
  LinkDirectionParams params;
  params.delay_s = 0.002;
  params.outages = {{0.1995, 0.1}, {0.4995, 0.011}};
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  const auto deliveries = Schedule(channel, 1000);
  // Edges between ticks: the sends at 0.200 … 0.299 s and 0.500 … 0.510 s fall inside.
  EXPECT_EQ(channel.stats().lost_outage, 100u + 11u);
  for (const auto& [tick, sequence] : deliveries) {
    EXPECT_FALSE(sequence >= 200 && sequence < 300) << sequence;
    EXPECT_FALSE(sequence >= 500 && sequence <= 510) << sequence;
  }
}

TEST(EmulatedChannel, OverlappingUnsortedOutagesLoseTheirUnion) {
  // Given in any order, overlapping, touching and nested: the union is [0.1, 0.25) ∪ [0.4, 0.45) ∪ [0.7, 0.8).
  LinkDirectionParams params;
  params.outages = {{0.7, 0.1}, {0.2, 0.05}, {0.1, 0.1}, {0.12, 0.01}, {0.4, 0.05}, {0.15, 0.02}};
  const std::vector<internal::OutageInterval> merged = internal::MergeOutages(params.outages);
  ASSERT_EQ(merged.size(), 3u);
  // A brute-force scan of the given list is the independent answer, at every 0.1 ms from -1 ms to 1 s.
  for (int i = -10; i <= 10000; ++i) {
    const double t = i * 1e-4;
    bool expected = false;
    for (const LinkOutage& o : params.outages) expected = expected || (t >= o.start_s && t < o.start_s + o.duration_s);
    EXPECT_EQ(internal::InMergedOutage(merged, t), expected) << "t = " << t;
  }
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  Schedule(channel, 1000);
  // Sends at 100 … 249, 400 … 449 and 700 … 799 ms (each interval's edges land on ticks within rounding).
  const std::uint64_t lost = channel.stats().lost_outage;
  EXPECT_GE(lost, 150u + 50u + 100u - 3u);
  EXPECT_LE(lost, 150u + 50u + 100u + 3u);
}

TEST(EmulatedChannel, RefusesMoreOutagesThanTheLimit) {
  LinkDirectionParams params;
  for (std::size_t i = 0; i <= kMaxLinkOutages; ++i) params.outages.push_back({1e-3 * static_cast<double>(i), 1e-4});
  try {
    params.ValidateOrThrow("link.command");
    FAIL() << "accepted " << params.outages.size() << " outages";
  } catch (const common::ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("link.command.outages (10001 intervals) must be <= 10000"), std::string::npos)
        << e.what();
  }
  params.outages.pop_back();
  EXPECT_NO_THROW(params.ValidateOrThrow("link.command"));
}

TEST(EmulatedChannel, FullStoreDropsWithoutAllocating) {
  LinkDirectionParams params;
  params.delay_s = 0.01;
  EmulatedChannel<SlaveFeedback> channel(params, kRate_Hz);
  ASSERT_EQ(channel.capacity(), 2u * (10u + 2u));
  for (std::uint64_t i = 0; i < 100; ++i) channel.Send(Feedback(i, 0.0), 0.0);  // 100 sends in one instant
  EXPECT_EQ(channel.stats().in_flight, 24u);
  EXPECT_EQ(channel.stats().overflow, 76u);
  ExpectConserved(channel.stats());
}

TEST(LinkDirectionParams, MessagesNameFieldValueAndRule) {
  const auto message = [](const LinkDirectionParams& p) {
    try {
      p.ValidateOrThrow("link.command");
    } catch (const common::ValidationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LinkDirectionParams p;
  p.delay_s = 0.1;
  p.jitter_s = 0.2;
  EXPECT_EQ(message(p), "link.command.jitter_s (200 ms) must be <= delay_s (100 ms): a delay cannot be negative");
  p = {};
  p.loss_probability = 0.6;
  p.loss_burst_length = 1.2;
  EXPECT_EQ(message(p),
            "link.command.loss_burst_length (1.2) must be large enough for the loss probability: p/(L(1 - p)) must "
            "be <= 1, i.e. L >= p/(1 - p) = 1.5");
  p = {};
  p.loss_probability = 1.0;
  EXPECT_NE(message(p).find("link.command.loss_probability (1)"), std::string::npos) << message(p);
  p = {};
  p.outages = {{0.1, -1.0}};
  EXPECT_NE(message(p).find("link.command.outages[0].duration_s"), std::string::npos) << message(p);
  p = {};
  p.delay_s = 1e6;
  EXPECT_THROW(EmulatedChannel<SlaveFeedback>(p, kRate_Hz), common::ValidationError);  // 2^24 slots at most
}

TEST(EmulatedInProcessLink, CommandsAndFeedbackArriveAfterTheirDelays) {
  LinkParams params;
  params.command.delay_s = 0.003;
  params.feedback.delay_s = 0.007;
  ManualClock clock;
  EmulatedInProcessLink link(params, kRate_Hz, kRate_Hz, clock);
  std::vector<std::uint64_t> command_arrival(100, 0), feedback_arrival(100, 0);
  for (std::uint64_t n = 0; n < 100; ++n) {
    clock.Set(static_cast<double>(n) * kPeriod_s);
    MasterCommand command;
    command.sequence = n;
    link.master_side().SendCommand(command);
    MasterCommand received_command;
    if (link.slave_side().ReceiveLatestCommand(&received_command)) command_arrival[received_command.sequence] = n;
    link.slave_side().SendFeedback(Feedback(n, clock.NowSeconds()));
    SlaveFeedback received_feedback;
    if (link.master_side().ReceiveLatestFeedback(&received_feedback)) {
      feedback_arrival[received_feedback.sequence] = n;
    }
  }
  for (std::uint64_t n = 0; n < 90; ++n) {
    EXPECT_EQ(command_arrival[n], n + 3) << n;
    EXPECT_EQ(feedback_arrival[n], n + 7) << n;
  }
}

TEST(EmulatedMasterSideTransport, DecoratesAnyTransport) {
  // In front of a plain in-process link (standing in for DDS): the command is held for its delay, feedback passes.
  InProcessLink inner(InProcessLinkParams{});
  ManualClock clock;
  LinkDirectionParams command;
  command.delay_s = 0.002;
  EmulatedMasterSideTransport master(inner.master_side(), command, kRate_Hz, clock);
  MasterCommand sent;
  sent.sequence = 1;
  master.SendCommand(sent);
  MasterCommand out;
  EXPECT_FALSE(inner.slave_side().ReceiveLatestCommand(&out));
  clock.Set(0.002);
  master.Pump();
  ASSERT_TRUE(inner.slave_side().ReceiveLatestCommand(&out));
  EXPECT_EQ(out.sequence, 1u);
  inner.slave_side().SendFeedback(Feedback(4, 0.002));
  SlaveFeedback feedback;
  ASSERT_TRUE(master.ReceiveLatestFeedback(&feedback));
  EXPECT_EQ(feedback.sequence, 4u);
}

}  // namespace
}  // namespace nanoteleop::teleop
