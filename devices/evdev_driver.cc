#include "devices/evdev_driver.h"

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "common/enum_names.h"
#include "common/error.h"
#include "common/text.h"
#include "common/validation.h"

namespace nanoteleop::devices {
namespace {

static_assert(sizeof(input_event) == EvdevDriver::kEventBytes, "struct input_event of a 64-bit Linux");

constexpr common::NameTable<EvdevMode, 2> kModeNames = {{
    {EvdevMode::kPosition, "position"},
    {EvdevMode::kRate, "rate"},
}};

constexpr common::NameTable<int, 27> kAxisNames = {{
    {ABS_X, "ABS_X"},         {ABS_Y, "ABS_Y"},           {ABS_Z, "ABS_Z"},           {ABS_RX, "ABS_RX"},
    {ABS_RY, "ABS_RY"},       {ABS_RZ, "ABS_RZ"},         {ABS_THROTTLE, "ABS_THROTTLE"},
    {ABS_RUDDER, "ABS_RUDDER"}, {ABS_WHEEL, "ABS_WHEEL"}, {ABS_GAS, "ABS_GAS"},       {ABS_BRAKE, "ABS_BRAKE"},
    {ABS_HAT0X, "ABS_HAT0X"}, {ABS_HAT0Y, "ABS_HAT0Y"},   {ABS_HAT1X, "ABS_HAT1X"},   {ABS_HAT1Y, "ABS_HAT1Y"},
    {ABS_HAT2X, "ABS_HAT2X"}, {ABS_HAT2Y, "ABS_HAT2Y"},   {ABS_HAT3X, "ABS_HAT3X"},   {ABS_HAT3Y, "ABS_HAT3Y"},
    {ABS_PRESSURE, "ABS_PRESSURE"}, {ABS_DISTANCE, "ABS_DISTANCE"}, {ABS_TILT_X, "ABS_TILT_X"},
    {ABS_TILT_Y, "ABS_TILT_Y"}, {ABS_TOOL_WIDTH, "ABS_TOOL_WIDTH"}, {ABS_VOLUME, "ABS_VOLUME"},
    {ABS_MISC, "ABS_MISC"},   {kEvdevNone, "none"},
}};

constexpr common::NameTable<int, 22> kButtonNames = {{
    {BTN_0, "BTN_0"},         {BTN_1, "BTN_1"},           {BTN_2, "BTN_2"},         {BTN_3, "BTN_3"},
    {BTN_4, "BTN_4"},         {BTN_5, "BTN_5"},           {BTN_6, "BTN_6"},         {BTN_7, "BTN_7"},
    {BTN_8, "BTN_8"},         {BTN_9, "BTN_9"},           {BTN_LEFT, "BTN_LEFT"},   {BTN_RIGHT, "BTN_RIGHT"},
    {BTN_MIDDLE, "BTN_MIDDLE"}, {BTN_TRIGGER, "BTN_TRIGGER"}, {BTN_THUMB, "BTN_THUMB"},
    {BTN_THUMB2, "BTN_THUMB2"}, {BTN_TOP, "BTN_TOP"},     {BTN_SOUTH, "BTN_SOUTH"}, {BTN_EAST, "BTN_EAST"},
    {BTN_NORTH, "BTN_NORTH"}, {BTN_WEST, "BTN_WEST"},     {kEvdevNone, "none"},
}};

constexpr std::array<std::uint32_t, 2> kButtonBits = {teleop::kButtonPrimary, teleop::kButtonSecondary};

// A code by name or number in [0, max_code]; nullopt for anything else.
template <std::size_t N>
std::optional<int> FindCode(const common::NameTable<int, N>& names, std::string_view token, int max_code) {
  if (const std::optional<int> named = common::TryParseName(names, token)) return named;
  const std::optional<long> number = common::ParseInteger(token);
  if (number && *number >= 0 && *number <= max_code) return static_cast<int>(*number);
  return std::nullopt;
}

[[noreturn]] void ThrowField(std::string_view field, std::string_view text, std::string_view rule) {
  throw common::ValidationError("EvdevParams." + std::string(field) + " (\"" + std::string(text) + "\") must " +
                                std::string(rule));
}

std::vector<std::string_view> Tokens(std::string_view text) {
  std::vector<std::string_view> tokens;
  for (std::string_view field : common::SplitFields(common::Trim(text), ' ')) {
    field = common::Trim(field);
    if (!field.empty()) tokens.push_back(field);
  }
  return tokens;
}

// True when a code other than kEvdevNone appears twice.
bool Repeats(std::span<const int> codes) {
  for (std::size_t i = 0; i < codes.size(); ++i) {
    for (std::size_t j = i + 1; j < codes.size(); ++j) {
      if (codes[i] != kEvdevNone && codes[i] == codes[j]) return true;
    }
  }
  return false;
}

template <std::size_t N>
std::string CodeName(const common::NameTable<int, N>& names, int code) {
  const std::string_view name = common::NameOf(names, code);
  return name == "unknown" ? std::to_string(code) : std::string(name);
}

bool TestBit(const unsigned long* bits, int bit) {
  constexpr int kBitsPerLong = 8 * sizeof(unsigned long);
  return (bits[bit / kBitsPerLong] >> (bit % kBitsPerLong)) & 1UL;
}

double SteadySeconds() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// The cause of a failed open(2) or ioctl(2), for `<path_key> (<path>): <cause>`.
std::string Cause(int error) {
  switch (error) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return "no such device";
    case EACCES:
    case EPERM:
      return "permission denied (reading an event device takes membership of its group, usually input, or a "
             "udev rule)";
    case ENOTTY:
    case EINVAL:
      return "not an input event device";
    default:
      return std::strerror(error);
  }
}

}  // namespace

std::string_view EvdevModeName(EvdevMode mode) noexcept { return common::NameOf(kModeNames, mode); }

EvdevMode ParseEvdevMode(std::string_view name) { return common::ParseName(kModeNames, "EvdevParams.mode", name); }

std::array<EvdevAxis, 3> ParseEvdevAxes(std::string_view text) {
  const std::vector<std::string_view> tokens = Tokens(text);
  if (tokens.size() != 3) ThrowField("axes", text, "be three axes (x y z), e.g. \"ABS_X -ABS_Y ABS_Z\"");
  std::array<EvdevAxis, 3> axes{};
  for (std::size_t i = 0; i < 3; ++i) {
    std::string_view token = tokens[i];
    const bool inverted = token.front() == '-';
    if (inverted) token.remove_prefix(1);
    const std::optional<int> code = FindCode(kAxisNames, token, ABS_MAX);
    if (!code) ThrowField("axes", text, "name EV_ABS axes (ABS_X … ABS_RZ, ABS_HAT0X …, a code 0 … 63 or none)");
    axes[i] = {*code, inverted && *code != kEvdevNone};
  }
  if (Repeats(std::array<int, 3>{axes[0].code, axes[1].code, axes[2].code})) {
    ThrowField("axes", text, "name each axis once");
  }
  return axes;
}

std::array<int, 2> ParseEvdevButtons(std::string_view text) {
  const std::vector<std::string_view> tokens = Tokens(text);
  if (tokens.size() != 2) ThrowField("buttons", text, "be two buttons (primary secondary), e.g. \"BTN_0 BTN_1\"");
  std::array<int, 2> buttons{};
  for (std::size_t i = 0; i < 2; ++i) {
    const std::optional<int> code = FindCode(kButtonNames, tokens[i], KEY_MAX);
    if (!code) ThrowField("buttons", text, "name EV_KEY codes (BTN_0 … BTN_9, BTN_TRIGGER, …, a code 0 … 767 or none)");
    buttons[i] = *code;
  }
  if (Repeats(buttons)) {
    ThrowField("buttons", text, "name two different buttons");
  }
  return buttons;
}

std::string EvdevAxisName(int code) { return CodeName(kAxisNames, code); }

void EvdevParams::ValidateOrThrow() const {
  const common::Validator v("EvdevParams");
  v.Require(!path.empty(), "path", 0.0, "", "a path (got an empty one)");
  v.InHalfOpenRange("dead_band", dead_band, "", 0.0, 1.0);
  v.Positive("speed", speed, "m/s");
  v.Positive("velocity_cutoff_hz", velocity_cutoff_hz, "Hz");
  for (std::size_t i = 0; i < 3; ++i) {
    v.Require(axes[i].code >= kEvdevNone && axes[i].code <= ABS_MAX, "axes", axes[i].code, "",
              "EV_ABS codes in [0, 63] or none");
  }
  for (const int button : buttons) {
    v.Require(button >= kEvdevNone && button <= KEY_MAX, "buttons", button, "", "EV_KEY codes in [0, 767] or none");
  }
  limits.ValidateOrThrow();
}

namespace {

// Throws `<path_key> (<path>): axis ABS_X has an empty range (0 … 0)` unless every mapped axis has r_min < r_max.
void CheckRanges(const EvdevParams& params, const std::array<EvdevAxisRange, 3>& ranges) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (params.axes[i].code == kEvdevNone || ranges[i].minimum < ranges[i].maximum) continue;
    throw common::ValidationError(params.path_key + " (" + params.path + "): axis " +
                                  EvdevAxisName(params.axes[i].code) + " has an empty range (" +
                                  std::to_string(ranges[i].minimum) + " … " + std::to_string(ranges[i].maximum) +
                                  ")");
  }
}

}  // namespace

EvdevDriver::Opened EvdevDriver::Open(const EvdevParams& params) {
  params.ValidateOrThrow();
  const std::string where = params.path_key + " (" + params.path + "): ";
  Opened opened;
  opened.fd = open(params.path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (opened.fd < 0) throw common::IoError(where + Cause(errno));
  try {
    int version = 0;
    if (ioctl(opened.fd, EVIOCGVERSION, &version) < 0) throw common::IoError(where + Cause(errno));
    unsigned long abs_bits[ABS_MAX / (8 * sizeof(unsigned long)) + 1] = {};
    unsigned long key_bits[KEY_MAX / (8 * sizeof(unsigned long)) + 1] = {};
    ioctl(opened.fd, EVIOCGBIT(EV_ABS, sizeof abs_bits), abs_bits);  // a device without EV_ABS leaves them clear
    ioctl(opened.fd, EVIOCGBIT(EV_KEY, sizeof key_bits), key_bits);
    for (std::size_t i = 0; i < 3; ++i) {
      const int code = params.axes[i].code;
      if (code == kEvdevNone) continue;
      if (!TestBit(abs_bits, code)) {
        throw common::ValidationError(where + "the device has no absolute axis " + EvdevAxisName(code) +
                                      " (EvdevParams.axes maps it to " + std::string(1, static_cast<char>('x' + i)) +
                                      ")");
      }
      input_absinfo info{};
      if (ioctl(opened.fd, EVIOCGABS(code), &info) < 0) throw common::IoError(where + Cause(errno));
      opened.ranges[i] = {info.minimum, info.maximum, info.value, info.flat};
    }
    for (const int button : params.buttons) {
      if (button != kEvdevNone && !TestBit(key_bits, button)) {
        throw common::ValidationError(where + "the device has no button " + CodeName(kButtonNames, button) +
                                      " (EvdevParams.buttons)");
      }
    }
    CheckRanges(params, opened.ranges);
  } catch (...) {
    close(opened.fd);
    throw;
  }
  int clock = CLOCK_MONOTONIC;
  ioctl(opened.fd, EVIOCSCLOCKID, &clock);  // older kernels keep CLOCK_REALTIME stamps: only differences are used
  return opened;
}

EvdevDriver::EvdevDriver(const EvdevParams& params) : EvdevDriver(params, Open(params), true) {}

EvdevDriver::EvdevDriver(const EvdevParams& params, int fd, const std::array<EvdevAxisRange, 3>& ranges)
    : EvdevDriver(params, Opened{fd, ranges}, false) {}

EvdevDriver::EvdevDriver(const EvdevParams& params, const Opened& opened, bool is_device)
    : params_(params),
      name_("evdev " + params.path),
      fd_(opened.fd),
      is_device_(is_device),
      ranges_(opened.ranges),
      velocity_(params.velocity_cutoff_hz) {
  try {
    params_.ValidateOrThrow();
    CheckRanges(params_, ranges_);
  } catch (...) {
    close(fd_);
    throw;
  }
  for (std::size_t i = 0; i < 3; ++i) pending_.raw[i] = ranges_[i].value;
  Resync();
  current_ = pending_;
  p_MH_ = 0.5 * (params_.limits.workspace.lower + params_.limits.workspace.upper);
}

EvdevDriver::~EvdevDriver() {
  if (fd_ >= 0) close(fd_);
}

void EvdevDriver::Resync() noexcept {
  if (!is_device_) return;
  for (std::size_t i = 0; i < 3; ++i) {
    if (params_.axes[i].code == kEvdevNone) continue;
    input_absinfo info{};
    if (ioctl(fd_, EVIOCGABS(params_.axes[i].code), &info) == 0) pending_.raw[i] = info.value;
  }
  unsigned long key_bits[KEY_MAX / (8 * sizeof(unsigned long)) + 1] = {};
  if (ioctl(fd_, EVIOCGKEY(sizeof key_bits), key_bits) < 0) return;
  pending_.buttons = 0;
  for (std::size_t b = 0; b < 2; ++b) {
    if (params_.buttons[b] != kEvdevNone && TestBit(key_bits, params_.buttons[b])) pending_.buttons |= kButtonBits[b];
  }
}

void EvdevDriver::Decode(const unsigned char* record) noexcept {
  input_event event{};
  std::memcpy(&event, record, sizeof event);
  ++counters_.events;
  if (event.type == EV_SYN) {
    if (event.code == SYN_DROPPED) {
      ++counters_.dropped_frames;
      dropping_ = true;
    } else if (event.code == SYN_REPORT) {
      if (dropping_) {
        dropping_ = false;
        Resync();
      }
      current_ = pending_;
      frame_stamp_s_ = static_cast<double>(event.input_event_sec) + 1e-6 * static_cast<double>(event.input_event_usec);
      new_frame_ = true;
      ++counters_.frames;
    }
    return;
  }
  if (dropping_) return;
  if (event.type == EV_ABS) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (params_.axes[i].code == event.code) pending_.raw[i] = event.value;
    }
  } else if (event.type == EV_KEY) {
    for (std::size_t b = 0; b < 2; ++b) {
      if (params_.buttons[b] != event.code) continue;
      pending_.buttons = event.value != 0 ? (pending_.buttons | kButtonBits[b]) : (pending_.buttons & ~kButtonBits[b]);
    }
  }
}

bool EvdevDriver::Drain() noexcept {
  for (int n = 0; n < kMaxReadsPerCall; ++n) {
    const ssize_t got = read(fd_, buffer_.data() + buffered_, buffer_.size() - buffered_);
    if (got == 0) return false;  // end of file: the writer of a pipe is gone
    if (got < 0) {
      if (errno == EINTR) continue;
      return errno == EAGAIN || errno == EWOULDBLOCK;  // ENODEV (unplugged) and any other error: gone
    }
    buffered_ += static_cast<std::size_t>(got);
    const std::size_t whole = buffered_ / kEventBytes * kEventBytes;
    for (std::size_t offset = 0; offset < whole; offset += kEventBytes) Decode(buffer_.data() + offset);
    std::memmove(buffer_.data(), buffer_.data() + whole, buffered_ - whole);  // a record split across reads
    buffered_ -= whole;
  }
  return true;
}

Eigen::Vector3d EvdevDriver::Deflection() const noexcept {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 3; ++i) {
    if (params_.axes[i].code == kEvdevNone) continue;
    const EvdevAxisRange& range = ranges_[i];
    const double half = 0.5 * (static_cast<double>(range.maximum) - range.minimum);
    const double centre = 0.5 * (static_cast<double>(range.maximum) + range.minimum);
    double value = std::clamp((current_.raw[i] - centre) / half, -1.0, 1.0);
    if (params_.axes[i].inverted) value = -value;
    const double band = std::max(params_.dead_band, std::min(range.flat / half, 0.99));
    u[static_cast<Eigen::Index>(i)] = std::copysign(std::max(0.0, std::abs(value) - band) / (1.0 - band), value);
  }
  return u;
}

teleop::HapticDriverStatus EvdevDriver::ReadAt(double now_s, teleop::HapticDriverReading& reading) noexcept {
  const double dt = has_read_ ? std::max(0.0, now_s - last_read_s_) : 0.0;
  has_read_ = true;
  last_read_s_ = now_s;
  if (!disconnected_ && !Drain()) disconnected_ = true;
  const scaling::WorkspaceBox& box = params_.limits.workspace;
  const bool fresh = std::exchange(new_frame_, false);
  if (params_.mode == EvdevMode::kPosition) {
    if (fresh) {  // also the last frame before the device went
      p_MH_ = 0.5 * (box.lower + box.upper) + Deflection().cwiseProduct(0.5 * box.Extent());
      v_MH_ = velocity_.Update(frame_stamp_s_, p_MH_);
    }
  } else if (!disconnected_) {
    p_MH_ += v_MH_ * dt;  // the rate held since the previous Read
    box.Clamp(&p_MH_);
    v_MH_ = params_.speed * Deflection();
    for (Eigen::Index i = 0; i < 3; ++i) {
      if ((p_MH_[i] >= box.upper[i] && v_MH_[i] > 0.0) || (p_MH_[i] <= box.lower[i] && v_MH_[i] < 0.0)) v_MH_[i] = 0.0;
    }
  }
  if (disconnected_) v_MH_.setZero();
  reading.time_s = now_s;
  reading.p_MH = p_MH_;
  reading.v_MH = v_MH_;
  reading.buttons = current_.buttons;
  if (disconnected_) return teleop::HapticDriverStatus::kDisconnected;
  return fresh || params_.mode == EvdevMode::kRate ? teleop::HapticDriverStatus::kOk
                                                    : teleop::HapticDriverStatus::kStale;
}

teleop::HapticDriverStatus EvdevDriver::Read(teleop::HapticDriverReading& reading) noexcept {
  return ReadAt(SteadySeconds(), reading);
}

void EvdevDriver::WriteForce(const Eigen::Vector3d& /*f_M*/) noexcept {}

}  // namespace nanoteleop::devices
