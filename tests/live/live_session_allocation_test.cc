// The live loop allocates nothing per tick (live/live_session.h): every C++ allocation of this test binary is
// counted (a replaced global operator new), and over a window of a running session without a run directory — so
// the loop's thread is the only one working while the test's thread sleeps — the count does not move.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <thread>

#include "config/scenario_schema.h"
#include "live/live_session.h"
#include "teleop/master_safety.h"

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace nanoteleop::live {
namespace {

TEST(LiveSessionAllocationTest, TheLoopAllocatesNothingPerTick) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=teleoperation");
  LiveSession session(scenario, LiveSessionOptions{});
  session.Start();
  // Past the safe start, with a move under way (the intention, the operator model and the slave all working).
  LiveCommand down;
  down.kind = LiveCommandKind::kMove;
  down.delta = {0.0, 0.0, -3e-3};
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (session.frames().Load().sample.safety_master_mode !=
             static_cast<std::int32_t>(teleop::MasterSafetyMode::kEngaged) ||
         session.frames().Load().timing.ticks < 300) {
    ASSERT_LT(std::chrono::steady_clock::now(), until);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(session.commands().Push(down));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::uint64_t ticks_before = session.frames().Load().timing.ticks;
  const std::uint64_t before = g_allocations.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::uint64_t after = g_allocations.load();
  const std::uint64_t ticks_after = session.frames().Load().timing.ticks;
  EXPECT_GT(ticks_after - ticks_before, 200u);
  EXPECT_EQ(after - before, 0u) << "allocations in " << ticks_after - ticks_before << " ticks";
  session.RequestStop();
  EXPECT_TRUE(session.Wait().ok);
}

}  // namespace
}  // namespace nanoteleop::live
