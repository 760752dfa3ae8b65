#include "devices/evdev_driver.h"

#include <fcntl.h>
#include <linux/input.h>
#include <linux/uinput.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "tests/teleop_dds/malloc_counter.h"

namespace nanoteleop::devices {
namespace {

using teleop::HapticDriverReading;
using teleop::HapticDriverStatus;

// The workspace of the tests: centre (0.01, 0, 0.02) m, half-extents (0.08, 0.06, 0.04) m.
EvdevParams TestParams(EvdevMode mode = EvdevMode::kPosition) {
  EvdevParams params;
  params.path = "test-pipe";
  params.mode = mode;
  params.dead_band = 0.0;
  params.limits.workspace.lower = {-0.07, -0.06, -0.02};
  params.limits.workspace.upper = {0.09, 0.06, 0.06};
  return params;
}

// Axis ranges as a SpaceMouse reports them (−350 … 350), resting at the centre.
// The workspace centre as the driver computes it (the midpoint of the bounds, rounded once).
const Eigen::Vector3d kCentre = 0.5 * (TestParams().limits.workspace.lower + TestParams().limits.workspace.upper);

constexpr std::array<EvdevAxisRange, 3> kRanges = {{{-350, 350, 0, 0}, {-350, 350, 0, 0}, {-350, 350, 0, 0}}};

input_event Event(std::uint16_t type, std::uint16_t code, std::int32_t value, double stamp_s = 0.0) {
  input_event event{};
  event.input_event_sec = static_cast<long>(stamp_s);
  event.input_event_usec = static_cast<long>(std::llround((stamp_s - std::floor(stamp_s)) * 1e6));
  event.type = type;
  event.code = code;
  event.value = value;
  return event;
}

// A pipe whose read end the driver adopts; the test writes struct input_event records into the other end.
class EvdevPipeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    int fds[2] = {-1, -1};
    ASSERT_EQ(pipe2(fds, O_NONBLOCK | O_CLOEXEC), 0) << std::strerror(errno);
    read_fd_ = fds[0];
    write_fd_ = fds[1];
  }
  void TearDown() override {
    if (write_fd_ >= 0) close(write_fd_);
    if (read_fd_ >= 0) close(read_fd_);  // not adopted
  }
  EvdevDriver Adopt(const EvdevParams& params, const std::array<EvdevAxisRange, 3>& ranges = kRanges) {
    const int fd = std::exchange(read_fd_, -1);
    return EvdevDriver(params, fd, ranges);
  }
  void Write(const std::vector<input_event>& events) {
    const std::size_t bytes = events.size() * sizeof(input_event);
    ASSERT_EQ(write(write_fd_, events.data(), bytes), static_cast<ssize_t>(bytes));
  }
  void WriteBytes(const void* data, std::size_t bytes) {
    ASSERT_EQ(write(write_fd_, data, bytes), static_cast<ssize_t>(bytes));
  }
  void CloseWriter() {
    close(write_fd_);
    write_fd_ = -1;
  }

  int read_fd_ = -1;
  int write_fd_ = -1;
};

TEST(EvdevNamesTest, AxesButtonsAndModeParse) {
  const std::array<EvdevAxis, 3> axes = ParseEvdevAxes("  ABS_RX -ABS_Y   none ");
  EXPECT_EQ(axes[0].code, ABS_RX);
  EXPECT_FALSE(axes[0].inverted);
  EXPECT_EQ(axes[1].code, ABS_Y);
  EXPECT_TRUE(axes[1].inverted);
  EXPECT_EQ(axes[2].code, kEvdevNone);
  EXPECT_EQ(ParseEvdevAxes("0 -5 40")[2].code, 40);
  EXPECT_EQ(ParseEvdevButtons("BTN_TRIGGER 289")[0], BTN_TRIGGER);
  EXPECT_EQ(ParseEvdevButtons("BTN_TRIGGER 289")[1], BTN_THUMB);
  EXPECT_EQ(ParseEvdevButtons("none BTN_0")[0], kEvdevNone);
  EXPECT_EQ(ParseEvdevMode("rate"), EvdevMode::kRate);
  EXPECT_EQ(EvdevModeName(EvdevMode::kPosition), "position");
  EXPECT_EQ(EvdevAxisName(ABS_HAT0Y), "ABS_HAT0Y");
  EXPECT_EQ(EvdevAxisName(0x30), "48");
}

TEST(EvdevNamesTest, RefusalsNameTheFieldTheTextAndTheRule) {
  auto message = [](auto&& parse) {
    try {
      parse();
    } catch (const common::ValidationError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([] { ParseEvdevAxes("ABS_X ABS_Y"); }),
            "EvdevParams.axes (\"ABS_X ABS_Y\") must be three axes (x y z), e.g. \"ABS_X -ABS_Y ABS_Z\"");
  EXPECT_EQ(message([] { ParseEvdevAxes("ABS_X ABS_Q ABS_Z"); }),
            "EvdevParams.axes (\"ABS_X ABS_Q ABS_Z\") must name EV_ABS axes (ABS_X … ABS_RZ, ABS_HAT0X …, a code 0 … "
            "63 or none)");
  EXPECT_EQ(message([] { ParseEvdevAxes("ABS_X 64 ABS_Z"); }).substr(0, 40), "EvdevParams.axes (\"ABS_X 64 ABS_Z\") must");
  EXPECT_EQ(message([] { ParseEvdevAxes("ABS_X -ABS_X ABS_Z"); }),
            "EvdevParams.axes (\"ABS_X -ABS_X ABS_Z\") must name each axis once");
  EXPECT_EQ(message([] { ParseEvdevAxes("none none none"); }), "no error");
  EXPECT_EQ(message([] { ParseEvdevButtons("BTN_0 BTN_0"); }),
            "EvdevParams.buttons (\"BTN_0 BTN_0\") must name two different buttons");
  EXPECT_EQ(message([] { ParseEvdevButtons("BTN_0 768"); }).substr(0, 38), "EvdevParams.buttons (\"BTN_0 768\") must");
  EXPECT_EQ(message([] { ParseEvdevMode("velocity"); }),
            "EvdevParams.mode (\"velocity\") must be one of position, rate");
  EvdevParams params;
  params.dead_band = 1.0;
  EXPECT_EQ(message([&] { params.ValidateOrThrow(); }).substr(0, 27), "EvdevParams.dead_band (1) m");
  params = EvdevParams{};
  params.speed = 0.0;
  EXPECT_EQ(message([&] { params.ValidateOrThrow(); }).substr(0, 21), "EvdevParams.speed (0 ");
}

TEST(EvdevOpenTest, ErrorsNameThePathKeyThePathAndTheCause) {
  EvdevParams params;
  params.path = "/dev/input/event99-does-not-exist";
  params.path_key = "device.evdev.path";
  try {
    EvdevDriver driver(params);
    FAIL() << "opened " << params.path;
  } catch (const common::IoError& error) {
    EXPECT_STREQ(error.what(), "device.evdev.path (/dev/input/event99-does-not-exist): no such device");
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("nanoteleop_evdev_" + std::to_string(getpid()));
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  params.path = file.string();
  try {
    EvdevDriver driver(params);
    FAIL() << "opened " << params.path;
  } catch (const common::IoError& error) {
    EXPECT_EQ(std::string(error.what()), "device.evdev.path (" + file.string() + "): not an input event device");
  }
  std::filesystem::remove(file);
}

TEST_F(EvdevPipeTest, EmptyAxisRangeIsRefused) {
  std::array<EvdevAxisRange, 3> ranges = kRanges;
  ranges[1] = {0, 0, 0, 0};
  try {
    Adopt(TestParams(), ranges);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "EvdevParams.path (test-pipe): axis ABS_Y has an empty range (0 … 0)");
  }
}

// Position mode: the full travel of each axis spans the workspace; events take effect at SYN_REPORT only.
TEST_F(EvdevPipeTest, PositionModeMapsTheRangeOntoTheWorkspaceAtEachReport) {
  EvdevDriver driver = Adopt(TestParams());
  EXPECT_FALSE(driver.renders_force());
  EXPECT_EQ(driver.name(), "evdev test-pipe");
  HapticDriverReading reading;
  ASSERT_EQ(driver.ReadAt(1.0, reading), HapticDriverStatus::kOk);  // the state at open
  EXPECT_EQ(reading.p_MH, kCentre);         // the centre: every axis at rest
  EXPECT_EQ(driver.ReadAt(1.001, reading), HapticDriverStatus::kStale);

  Write({Event(EV_ABS, ABS_X, 350), Event(EV_ABS, ABS_Y, -350), Event(EV_ABS, ABS_Z, 175)});
  EXPECT_EQ(driver.ReadAt(1.002, reading), HapticDriverStatus::kStale);  // no SYN_REPORT yet
  EXPECT_EQ(reading.p_MH, kCentre);
  Write({Event(EV_SYN, SYN_REPORT, 0, 1.0)});
  ASSERT_EQ(driver.ReadAt(1.003, reading), HapticDriverStatus::kOk);
  EXPECT_DOUBLE_EQ(reading.time_s, 1.003);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.09);   // upper x
  EXPECT_DOUBLE_EQ(reading.p_MH.y(), -0.06);  // lower y
  EXPECT_DOUBLE_EQ(reading.p_MH.z(), 0.04);   // half way up: 0.02 + 0.5·0.04
  // Beyond the range: clamped to it. An event of another axis or type is ignored.
  Write({Event(EV_ABS, ABS_X, 1000), Event(EV_ABS, ABS_RZ, 300), Event(EV_REL, REL_X, 5),
         Event(EV_SYN, SYN_REPORT, 0, 1.01)});
  ASSERT_EQ(driver.ReadAt(1.004, reading), HapticDriverStatus::kOk);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.09);
  EXPECT_EQ(driver.counters().frames, 2u);
  EXPECT_EQ(driver.counters().events, 8u);
}

// Dead band b: |u| ≤ b reads 0, the rest is stretched back to full scale; an inverted axis is negated; the device's
// flat counts when larger; an unmapped axis stays at the centre.
TEST_F(EvdevPipeTest, DeadBandInversionAndUnmappedAxes) {
  EvdevParams params = TestParams();
  params.dead_band = 0.2;
  params.axes = ParseEvdevAxes("-ABS_X ABS_Y none");
  std::array<EvdevAxisRange, 3> ranges = kRanges;
  ranges[1].flat = 140;  // 0.4 of the half range: larger than the dead band
  EvdevDriver driver = Adopt(params, ranges);
  HapticDriverReading reading;
  Write({Event(EV_ABS, ABS_X, 70), Event(EV_ABS, ABS_Y, 210), Event(EV_ABS, ABS_Z, 350),
         Event(EV_SYN, SYN_REPORT, 0)});
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.01);  // |u| = 0.2: inside the band
  EXPECT_NEAR(reading.p_MH.y(), (0.6 - 0.4) / (1.0 - 0.4) * 0.06, 1e-15);
  EXPECT_DOUBLE_EQ(reading.p_MH.z(), 0.02);  // ABS_Z is not mapped
  Write({Event(EV_ABS, ABS_X, 210), Event(EV_SYN, SYN_REPORT, 0)});
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_NEAR(reading.p_MH.x(), 0.01 - (0.6 - 0.2) / 0.8 * 0.08, 1e-15);  // inverted
}

TEST_F(EvdevPipeTest, ButtonsFollowKeyEvents) {
  EvdevParams params = TestParams();
  params.buttons = ParseEvdevButtons("BTN_TRIGGER BTN_THUMB");
  EvdevDriver driver = Adopt(params);
  HapticDriverReading reading;
  Write({Event(EV_KEY, BTN_TRIGGER, 1), Event(EV_KEY, BTN_0, 1), Event(EV_SYN, SYN_REPORT, 0)});
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_EQ(reading.buttons, teleop::kButtonPrimary);
  Write({Event(EV_KEY, BTN_THUMB, 1), Event(EV_KEY, BTN_TRIGGER, 2), Event(EV_SYN, SYN_REPORT, 0)});  // 2: repeat
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_EQ(reading.buttons, teleop::kButtonPrimary | teleop::kButtonSecondary);
  Write({Event(EV_KEY, BTN_TRIGGER, 0), Event(EV_SYN, SYN_REPORT, 0)});
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_EQ(reading.buttons, teleop::kButtonSecondary);
}

// A record split across two writes is decoded once it is whole; after SYN_DROPPED everything up to and including
// the next SYN_REPORT is discarded.
TEST_F(EvdevPipeTest, SplitRecordsAndDroppedFrames) {
  EvdevDriver driver = Adopt(TestParams());
  HapticDriverReading reading;
  const input_event x = Event(EV_ABS, ABS_X, 350);
  const input_event report = Event(EV_SYN, SYN_REPORT, 0);
  WriteBytes(&x, 10);
  EXPECT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);  // the state at open
  EXPECT_EQ(driver.counters().events, 0u);
  WriteBytes(reinterpret_cast<const unsigned char*>(&x) + 10, sizeof x - 10);
  WriteBytes(&report, sizeof report);
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.09);

  Write({Event(EV_SYN, SYN_DROPPED, 0), Event(EV_ABS, ABS_X, -350), Event(EV_SYN, SYN_REPORT, 0)});
  driver.ReadAt(0.0, reading);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.09);  // the event in the dropped frame never took effect
  EXPECT_EQ(driver.counters().dropped_frames, 1u);
  Write({Event(EV_ABS, ABS_X, -350), Event(EV_SYN, SYN_REPORT, 0)});
  ASSERT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kOk);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), -0.07);
}

// Velocity in position mode: backward differences over the event stamps through the low-pass. A constant speed
// converges to it (gain per 10 ms at 50 Hz: 1 − e^(−π) = 0.957, so after 5 frames the error is < 1e-6 of it).
TEST_F(EvdevPipeTest, PositionModeVelocityFollowsTheEventStamps) {
  EvdevDriver driver = Adopt(TestParams());
  HapticDriverReading reading;
  driver.ReadAt(0.0, reading);
  for (int k = 0; k <= 10; ++k) {
    Write({Event(EV_ABS, ABS_X, 35 * k), Event(EV_SYN, SYN_REPORT, 0, 5.0 + 0.01 * k)});
    driver.ReadAt(0.001 * k, reading);
  }
  const double speed = 0.1 * 0.08 / 0.01;  // 35/350 of the half-extent per 10 ms
  EXPECT_NEAR(reading.v_MH.x(), speed, 1e-6 * speed);
  EXPECT_EQ(reading.v_MH.y(), 0.0);
  EXPECT_EQ(driver.ReadAt(0.02, reading), HapticDriverStatus::kStale);
  EXPECT_NEAR(reading.v_MH.x(), speed, 1e-6 * speed);  // held while nothing new arrives
}

// Rate mode: the deflection read at one Read is the hand velocity until the next, integrated from the workspace
// centre and clamped to the workspace; an axis against the boundary reports no velocity outward.
TEST_F(EvdevPipeTest, RateModeIntegratesTheDeflectionAndClampsToTheWorkspace) {
  EvdevParams params = TestParams(EvdevMode::kRate);
  params.speed = 0.1;
  EvdevDriver driver = Adopt(params);
  HapticDriverReading reading;
  ASSERT_EQ(driver.ReadAt(10.0, reading), HapticDriverStatus::kOk);
  EXPECT_EQ(reading.p_MH, kCentre);
  EXPECT_EQ(reading.v_MH, Eigen::Vector3d::Zero());
  Write({Event(EV_ABS, ABS_X, 175), Event(EV_ABS, ABS_Z, -350), Event(EV_SYN, SYN_REPORT, 0)});
  ASSERT_EQ(driver.ReadAt(10.1, reading), HapticDriverStatus::kOk);
  EXPECT_EQ(reading.p_MH, kCentre);  // at rest until now
  EXPECT_DOUBLE_EQ(reading.v_MH.x(), 0.05);
  EXPECT_DOUBLE_EQ(reading.v_MH.z(), -0.1);
  // Held, no new events: the hand keeps moving (kOk) for 0.2 s.
  ASSERT_EQ(driver.ReadAt(10.3, reading), HapticDriverStatus::kOk);
  EXPECT_NEAR(reading.p_MH.x(), 0.01 + 0.05 * 0.2, 1e-15);
  EXPECT_NEAR(reading.p_MH.z(), 0.02 - 0.1 * 0.2, 1e-15);  // 0.0 m: 2 cm above the lower z bound
  EXPECT_DOUBLE_EQ(reading.v_MH.z(), -0.1);
  ASSERT_EQ(driver.ReadAt(10.8, reading), HapticDriverStatus::kOk);
  EXPECT_DOUBLE_EQ(reading.p_MH.z(), -0.02);  // clamped at the lower bound
  EXPECT_EQ(reading.v_MH.z(), 0.0);
  EXPECT_NEAR(reading.p_MH.x(), 0.01 + 0.05 * 0.7, 1e-15);
  EXPECT_DOUBLE_EQ(reading.v_MH.x(), 0.05);
  // Released: it stays where it is.
  Write({Event(EV_ABS, ABS_X, 0), Event(EV_ABS, ABS_Z, 0), Event(EV_SYN, SYN_REPORT, 0)});
  driver.ReadAt(11.0, reading);
  const Eigen::Vector3d rest = reading.p_MH;
  driver.ReadAt(12.0, reading);
  EXPECT_EQ(reading.p_MH, rest);
  EXPECT_EQ(reading.v_MH, Eigen::Vector3d::Zero());
}

TEST_F(EvdevPipeTest, EndOfTheStreamIsADisconnect) {
  EvdevDriver driver = Adopt(TestParams());
  HapticDriverReading reading;
  Write({Event(EV_ABS, ABS_X, 350), Event(EV_SYN, SYN_REPORT, 0)});
  CloseWriter();
  EXPECT_EQ(driver.ReadAt(0.0, reading), HapticDriverStatus::kDisconnected);
  EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.09);  // what arrived before the end still counts
  EXPECT_EQ(driver.ReadAt(0.1, reading), HapticDriverStatus::kDisconnected);
  EXPECT_EQ(reading.v_MH, Eigen::Vector3d::Zero());
}

// Read never allocates (the malloc counter sees every malloc of this thread, C++ new included), with events
// pending, split records and nothing pending.
TEST_F(EvdevPipeTest, ReadAllocatesNothing) {
  EvdevDriver driver = Adopt(TestParams(EvdevMode::kRate));
  HapticDriverReading reading;
  std::vector<input_event> burst;
  for (int k = 0; k < 200; ++k) {
    burst.push_back(Event(EV_ABS, ABS_Y, k));
    burst.push_back(Event(EV_SYN, SYN_REPORT, 0, 0.001 * k));
  }
  Write(burst);
  testing::t_mallocs = 0;
  testing::t_count_mallocs = true;
  for (int k = 0; k < 100; ++k) {
    driver.Read(reading);
    driver.WriteForce(Eigen::Vector3d(1.0, 2.0, 3.0));
  }
  testing::t_count_mallocs = false;
  EXPECT_EQ(testing::t_mallocs, 0);
  EXPECT_EQ(driver.counters().frames, 200u);
}

// The whole path through the kernel: a uinput virtual device with three absolute axes and two buttons, opened by
// its /dev/input/eventN path (EVIOCGABS ranges, EVIOCGBIT checks, non-blocking reads).
TEST(EvdevUinputTest, VirtualDeviceThroughTheKernel) {
  const int uinput = open("/dev/uinput", O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (uinput < 0) {
    GTEST_SKIP() << "/dev/uinput cannot be opened (" << std::strerror(errno)
                 << "): no uinput on this machine (modprobe uinput as root), so the kernel path is not tested; the "
                    "event decoding is tested through a pipe (EvdevPipeTest)";
  }
  ASSERT_EQ(ioctl(uinput, UI_SET_EVBIT, EV_KEY), 0);
  ASSERT_EQ(ioctl(uinput, UI_SET_KEYBIT, BTN_0), 0);
  ASSERT_EQ(ioctl(uinput, UI_SET_KEYBIT, BTN_1), 0);
  ASSERT_EQ(ioctl(uinput, UI_SET_EVBIT, EV_ABS), 0);
  for (const int code : {ABS_X, ABS_Y, ABS_Z}) {
    ASSERT_EQ(ioctl(uinput, UI_SET_ABSBIT, code), 0);
    uinput_abs_setup abs{};
    abs.code = static_cast<std::uint16_t>(code);
    abs.absinfo.minimum = -350;
    abs.absinfo.maximum = 350;
    ASSERT_EQ(ioctl(uinput, UI_ABS_SETUP, &abs), 0);
  }
  uinput_setup setup{};
  setup.id.bustype = BUS_VIRTUAL;
  std::snprintf(setup.name, sizeof setup.name, "nanoteleop evdev test %d", getpid());
  ASSERT_EQ(ioctl(uinput, UI_DEV_SETUP, &setup), 0);
  ASSERT_EQ(ioctl(uinput, UI_DEV_CREATE), 0);
  char sysname[64] = {};
  ASSERT_GE(ioctl(uinput, UI_GET_SYSNAME(sizeof sysname), sysname), 0);
  // /sys/devices/virtual/input/<sysname>/eventN names the event node.
  std::string event_node;
  for (int attempt = 0; attempt < 100 && event_node.empty(); ++attempt) {
    std::error_code error;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::string("/sys/devices/virtual/input/") + sysname, error)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("event", 0) == 0) event_node = "/dev/input/" + name;
    }
    if (event_node.empty() || !std::filesystem::exists(event_node)) {
      event_node.clear();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ASSERT_FALSE(event_node.empty()) << "no event node for " << sysname;
  {
    EvdevParams params = TestParams();
    params.path = event_node;
    EvdevDriver driver(params);
    EXPECT_EQ(driver.ranges()[0].minimum, -350);
    EXPECT_EQ(driver.ranges()[2].maximum, 350);
    const std::vector<input_event> events = {Event(EV_ABS, ABS_X, 350), Event(EV_ABS, ABS_Y, -350),
                                             Event(EV_KEY, BTN_1, 1), Event(EV_SYN, SYN_REPORT, 0)};
    for (const input_event& event : events) ASSERT_EQ(write(uinput, &event, sizeof event), ssize_t{sizeof event});
    HapticDriverReading reading;
    HapticDriverStatus status = driver.Read(reading);  // the state at open
    for (int attempt = 0; attempt < 100 && driver.counters().frames == 0; ++attempt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      status = driver.Read(reading);
    }
    ASSERT_EQ(status, HapticDriverStatus::kOk);
    EXPECT_DOUBLE_EQ(reading.p_MH.x(), 0.09);
    EXPECT_DOUBLE_EQ(reading.p_MH.y(), -0.06);
    EXPECT_EQ(reading.buttons, teleop::kButtonSecondary);
    // A device without the mapped axis is refused, naming it.
    params.axes = ParseEvdevAxes("ABS_X ABS_Y ABS_RZ");
    try {
      EvdevDriver refused(params);
      ADD_FAILURE() << "ABS_RZ accepted";
    } catch (const common::ValidationError& error) {
      EXPECT_EQ(std::string(error.what()),
                "EvdevParams.path (" + event_node + "): the device has no absolute axis ABS_RZ (EvdevParams.axes maps "
                                                    "it to z)");
    }
  }
  ioctl(uinput, UI_DEV_DESTROY);
  close(uinput);
}

}  // namespace
}  // namespace nanoteleop::devices
