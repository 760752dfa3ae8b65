#include "actuators/piezo_stage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "common/validation.h"

// Counts heap allocations so the test can check that Step() allocates nothing.
namespace {
int g_allocations = 0;
}  // namespace
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace nanoteleop::actuators {
namespace {

constexpr double kDt = 1e-4;  // 10 kHz tick: 20 ticks per period of the 500 Hz mode, 5 of the 2 kHz one

PiezoStageParams AllAxes(PiezoAxisMode mode) {
  PiezoStageParams p;
  for (auto& axis : p.axes) axis.mode = mode;
  return p;
}

struct LoopResult {
  double stroke = 0.0;
  double width = 0.0;  // max over command levels of |x_desc − x_asc| (m)
};

// Triangle command range_min → range_max → range_min on every axis, `cycles` periods; loop of the last one on
// axis `axis`: pairs tick k and N − k of the period (same command).
LoopResult RunTriangle(const PiezoStage& stage, double period, int cycles, int axis) {
  const int n = static_cast<int>(std::lround(period / kDt));
  PiezoStageState state;
  StageOutput out;
  std::vector<double> x;
  for (int k = 1; k <= cycles * n; ++k) {
    const double phase = static_cast<double>(k % n) / n;
    const double tri = phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase;
    StageCommand command;
    for (int i = 0; i < 3; ++i) {
      const auto& a = stage.params().axes[static_cast<std::size_t>(i)];
      command.position(i) = a.range_min + (a.range_max - a.range_min) * tri;
    }
    EXPECT_EQ(stage.Step(command, &state, &out), PiezoStatus::kOk);
    x.push_back(out.position(axis));
  }
  // x[j] is the position after tick j + 1, whose command has phase ((j + 1) mod n)/n.
  const std::size_t base = static_cast<std::size_t>((cycles - 1) * n) - 1;  // phase 0 of the last period
  LoopResult r;
  const auto first = x.begin() + static_cast<std::ptrdiff_t>(base);
  const auto last = first + n + 1;
  r.stroke = *std::max_element(first, last) - *std::min_element(first, last);
  for (int k = 0; k <= n / 2; ++k) {
    r.width = std::max(r.width, std::abs(x[base + static_cast<std::size_t>(n - k)] - x[base + static_cast<std::size_t>(k)]));
  }
  return r;
}

// V12 (docs/models.md §11): open loop, large signal, the default Bouc–Wen (+ creep γ = 0.015): hysteresis 10–15 % of
// stroke (the PI tutorial's large-signal range; the bare Bouc–Wen loop is 12.5 %, V14).
TEST(PiezoStageTest, OpenLoopShowsV12Hysteresis) {
  const PiezoStage stage(AllAxes(PiezoAxisMode::kOpenLoop), kDt);
  for (int axis : {0, 2}) {
    const LoopResult r = RunTriangle(stage, 1.0, 3, axis);
    std::cout << "open loop axis " << axis << ": stroke " << r.stroke * 1e6 << " um, hysteresis "
              << 100 * r.width / r.stroke << " % of stroke\n";
    EXPECT_GT(r.width / r.stroke, 0.10);
    EXPECT_LT(r.width / r.stroke, 0.15);
  }
}

// Closed loop removes hysteresis and creep in steady state: < 0.1 % of stroke for a slow (0.2 Hz) triangle.
// Expected residual: the integrator lags the hysteretic drift rate (≤ A·ramp rate = 6 µm/s) by
// 6 µm/s / (2π·100 1/s) ≈ 10 nm per branch → ~0.02 % of 100 µm.
TEST(PiezoStageTest, ClosedLoopRemovesHysteresis) {
  const PiezoStage stage(AllAxes(PiezoAxisMode::kClosedLoop), kDt);
  for (int axis : {0, 2}) {
    const LoopResult r = RunTriangle(stage, 5.0, 3, axis);
    std::cout << "closed loop axis " << axis << ": stroke " << r.stroke * 1e6 << " um, hysteresis "
              << 100 * r.width / r.stroke << " % of stroke\n";
    EXPECT_LT(r.width / r.stroke, 1e-3);
    EXPECT_GT(r.stroke, 0.99 * stage.params().axes[static_cast<std::size_t>(axis)].range_max);
  }
}

// Open loop with the inverse Prandtl–Ishlinskii feed-forward: hysteresis well below the uncompensated 10–15 %
// (creep is not compensated, so the bar is a few percent rather than the 1 % of the pure-hysteresis test).
TEST(PiezoStageTest, InverseFeedforwardReducesOpenLoopHysteresis) {
  PiezoStageParams p = AllAxes(PiezoAxisMode::kOpenLoop);
  for (auto& a : p.axes) a.inverse_feedforward = true;
  const PiezoStage stage(p, kDt);
  EXPECT_EQ(stage.feedforward_inverse(0).operator_count, 16);
  const LoopResult r = RunTriangle(stage, 1.0, 3, 0);
  std::cout << "open loop + inverse PI: hysteresis " << 100 * r.width / r.stroke << " % of stroke\n";
  EXPECT_LT(r.width / r.stroke, 0.03);
}

// Commands outside [range_min, range_max] are clamped and flagged; the stage settles at the limit.
TEST(PiezoStageTest, CommandSaturationIsReported) {
  const PiezoStage stage(PiezoStageParams{}, kDt);  // closed loop
  PiezoStageState state;
  StageOutput out;
  StageCommand command;
  command.position = Eigen::Vector3d(120e-6, -5e-6, 5e-6);
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(stage.Step(command, &state, &out), PiezoStatus::kOk);
  EXPECT_TRUE(out.flags[0] & kStageFlagCommandAboveRange);
  EXPECT_TRUE(out.flags[1] & kStageFlagCommandBelowRange);
  EXPECT_EQ(out.flags[2], kStageFlagNone);
  // Settled to the clamped targets within 1e-4 of the range after 0.2 s (loop time constant ~ 2 ms).
  EXPECT_NEAR(out.position(0), 100e-6, 1e-8);
  EXPECT_NEAR(out.position(1), 0.0, 1e-8);
  EXPECT_NEAR(out.position(2), 5e-6, 1e-9);
  EXPECT_NEAR(state.time, 2000 * kDt, 1e-12);
  // Non-finite command: rejected, state untouched.
  const PiezoStageState before = state;
  command.position(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(stage.Step(command, &state, &out), PiezoStatus::kNonFiniteInput);
  EXPECT_EQ(out.flags[1], kStageFlagNonFiniteCommand);
  EXPECT_EQ(state.time, before.time);
  EXPECT_EQ(state.axes[0].dynamics.position, before.axes[0].dynamics.position);
}

// Anti-windup: the voltage limit is lowered to 80 V so that 100 µm is out of reach; after 0.2 s pinned at the
// limit the command drops to 30 µm. With conditional integration the axis settles (within 0.1 µm = 1e-3 of the
// range) quickly; without it the wound-up integrator holds the voltage at the limit and recovery is much slower.
double SettleTimeAfterSaturation(bool anti_windup, bool* saw_voltage_flag) {
  PiezoStageParams p;
  p.axes[0].voltage_max = 80.0;
  p.axes[0].anti_windup = anti_windup;
  const PiezoStage stage(p, kDt);
  PiezoStageState state;
  StageOutput out;
  StageCommand command;
  command.position = Eigen::Vector3d(100e-6, 0.0, 0.0);
  *saw_voltage_flag = false;
  for (int k = 0; k < 2000; ++k) {
    stage.Step(command, &state, &out);
    *saw_voltage_flag = *saw_voltage_flag || (out.flags[0] & kStageFlagVoltageAtMaximum);
  }
  command.position(0) = 30e-6;
  double last_outside = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    stage.Step(command, &state, &out);
    if (std::abs(out.position(0) - 30e-6) > 0.1e-6) last_outside = k * kDt;
  }
  return last_outside;
}

TEST(PiezoStageTest, AntiWindupRecoversQuickly) {
  bool flagged = false;
  const double with = SettleTimeAfterSaturation(true, &flagged);
  EXPECT_TRUE(flagged);
  const double without = SettleTimeAfterSaturation(false, &flagged);
  std::cout << "settling after saturation: " << with * 1e3 << " ms with anti-windup, " << without * 1e3
            << " ms without\n";
  EXPECT_LT(with, 0.02);  // ln(40 µm/0.1 µm) ≈ 6 loop time constants of ~2 ms ≈ 12 ms, plus margin
  EXPECT_GT(without, 3.0 * with);  // the test can fail: windup must be visible without the protection
}

// Sensor quantisation q: the reading is a multiple of q and the closed loop holds the target to within ~q.
TEST(PiezoStageTest, SensorResolutionQuantisesReading) {
  PiezoStageParams p;
  p.axes[0].sensor_resolution = 10e-9;
  const PiezoStage stage(p, kDt);
  PiezoStageState state;
  StageOutput out;
  StageCommand command;
  command.position = Eigen::Vector3d(33.333e-6, 0.0, 0.0);
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    stage.Step(command, &state, &out);
    if (k > 2000) worst = std::max(worst, std::abs(out.position(0) - 33.333e-6));
  }
  const double ratio = out.measured_position(0) / 10e-9;
  EXPECT_NEAR(ratio, std::round(ratio), 1e-6);
  EXPECT_LT(worst, 2 * 10e-9);  // limit cycle bounded by the quantisation step (±q, plus the ±q/2 of rounding)
}

// kIdealClosedLoop is the bare §12 second-order response: no hysteresis at all, DC gain 1.
TEST(PiezoStageTest, IdealClosedLoopIsSecondOrder) {
  const PiezoStage stage(AllAxes(PiezoAxisMode::kIdealClosedLoop), kDt);
  const LoopResult r = RunTriangle(stage, 1.0, 2, 0);
  // Width = lag of a 500 Hz, ζ = 0.7 mode on a 200 µm/s ramp: 2·(2ζ/ω_n)·rate = 2·0.446 ms·200 µm/s ≈ 0.18 µm,
  // nothing from hysteresis (which would be ~12 µm).
  EXPECT_LT(r.width, 0.25e-6);
  EXPECT_GT(r.width, 0.1e-6);
}

// Per-tick code allocates nothing (docs/architecture.md "no allocation per tick"), in every mode, with the
// inverse feed-forward and with saturation active.
TEST(PiezoStageTest, StepDoesNotAllocate) {
  PiezoStageParams p;
  p.axes[0].mode = PiezoAxisMode::kOpenLoop;
  p.axes[0].inverse_feedforward = true;
  p.axes[1].inverse_feedforward = true;  // closed loop with inverse feed-forward
  p.axes[2].mode = PiezoAxisMode::kIdealClosedLoop;
  const int before_setup = g_allocations;
  const PiezoStage stage(p, kDt);
  EXPECT_GT(g_allocations, before_setup);  // the counter works: setup (fits) does allocate
  PiezoStageState state;
  StageOutput out;
  StageCommand command;
  const int before = g_allocations;
  for (int k = 0; k < 1000; ++k) {
    command.position = Eigen::Vector3d(1e-7 * k, 150e-6 * std::sin(0.01 * k), 5e-6);
    stage.Step(command, &state, &out);
  }
  EXPECT_EQ(g_allocations, before);
}

TEST(PiezoStageTest, Validation) {
  PiezoStageParams p;
  p.axes[2].range_max = -1e-6;
  try {
    p.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "piezo_stage.z.range_max (-1 µm) must be > range_min (0 m)");
  }
  EXPECT_THROW(PiezoStage(PiezoStageParams{}, 0.0), common::ValidationError);
  p = {};
  p.axes[1].hysteresis.piezo_gain = 0.0;
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
  EXPECT_DOUBLE_EQ(MakeDefaultZAxisParams().range_max, 10e-6);
  EXPECT_DOUBLE_EQ(PiezoStageParams{}.axes[2].dynamics.natural_frequency, 2000.0);
}

}  // namespace
}  // namespace nanoteleop::actuators
