#include "common/latest_value.h"

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

#include <gtest/gtest.h>


namespace nanoteleop::common {
namespace {

// A record whose fields all hold the same counter: a torn read (half of one write, half of another) shows as two
// different fields. 96 words (768 bytes, the size of a FeedbackFrame), so a write spans many cache lines.
struct Stamped {
  std::array<std::uint64_t, 96> fields{};
};

TEST(LatestValueTest, StartsAtTheDefaultValueWithVersionZero) {
  LatestValue<Stamped> value;
  std::uint64_t version = 99;
  const Stamped loaded = value.Load(&version);
  EXPECT_EQ(version, 0u);
  for (std::uint64_t field : loaded.fields) EXPECT_EQ(field, 0u);
}

TEST(LatestValueTest, VersionCountsStores) {
  LatestValue<Stamped> value;
  Stamped stamped;
  for (std::uint64_t i = 1; i <= 5; ++i) {
    stamped.fields.fill(i);
    value.Store(stamped);
  }
  std::uint64_t version = 0;
  EXPECT_EQ(value.Load(&version).fields[7], 5u);
  EXPECT_EQ(version, 5u);
}

// One writer storing as fast as it can, two readers loading as fast as they can: every value read is whole, and
// the values a reader sees never go backwards. The writer goes on until each reader has loaded many times while
// it was writing, so the two really overlap even on a loaded machine.
TEST(LatestValueTest, ReadersNeverSeeATornOrOlderValue) {
  LatestValue<Stamped> value;
  constexpr std::uint64_t kMinWrites = 2000000;
  constexpr std::uint64_t kMinReadsEach = 200000;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> torn{0};
  std::atomic<std::uint64_t> backwards{0};
  std::array<std::atomic<std::uint64_t>, 2> reads{};
  auto reader = [&](std::atomic<std::uint64_t>& count) {
    std::uint64_t last = 0;
    do {
      const Stamped loaded = value.Load();
      for (std::uint64_t field : loaded.fields) {
        if (field != loaded.fields[0]) torn.fetch_add(1);
      }
      if (loaded.fields[0] < last) backwards.fetch_add(1);
      last = loaded.fields[0];
      count.fetch_add(1, std::memory_order_relaxed);
    } while (!done.load(std::memory_order_acquire));
  };
  std::thread first(reader, std::ref(reads[0]));
  std::thread second(reader, std::ref(reads[1]));
  Stamped stamped;
  std::uint64_t written = 0;
  while (written < kMinWrites || reads[0].load() < kMinReadsEach || reads[1].load() < kMinReadsEach) {
    stamped.fields.fill(++written);
    value.Store(stamped);
  }
  done.store(true, std::memory_order_release);
  first.join();
  second.join();
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_EQ(backwards.load(), 0u);
  EXPECT_EQ(value.Load().fields[95], written);
}

}  // namespace
}  // namespace nanoteleop::common
