#pragma once
/// A Linux input device (/dev/input/eventN: a 3-D mouse such as a SpaceMouse, a joystick, a gamepad) as the hand of
/// a live session (teleop/haptic_driver.h; docs/live.md "Devices"). Such a device cannot render force:
/// renders_force() is false and WriteForce does nothing, so the loop shows the felt force instead.
///
/// Input (the kernel's evdev protocol, Documentation/input/input.rst and event-codes.rst of the Linux kernel):
/// struct input_event records {time, type, code, value}. EV_ABS events of the three mapped axes and EV_KEY events of
/// the two mapped buttons are collected and take effect together at the frame's EV_SYN/SYN_REPORT (a frame is one
/// consistent state of the device). After EV_SYN/SYN_DROPPED (the kernel's buffer overran) every event up to and
/// including the next SYN_REPORT is discarded and, on a real device, the state is read back with EVIOCGABS and
/// EVIOCGKEY, as the kernel documentation prescribes. Other event types and codes are ignored.
///
/// Each mapped axis value r with range [r_min, r_max] (EVIOCGABS at open) becomes a deflection
///   u = clamp((r − r_c)/r_h, −1, 1),  r_c = (r_min + r_max)/2,  r_h = (r_max − r_min)/2,
/// negated for an inverted axis, then the dead band b (EvdevParams::dead_band; the device's own absinfo.flat when
/// larger) is cut out and the rest stretched back to full scale: u_db = sgn(u)·max(0, |u| − b)/(1 − b).
///   position mode:  p_MH,i = c_i + u_db,i·h_i, with c and h the centre and half-extent of limits().workspace (the
///                   device's full travel spans the workspace); v_MH is the backward difference of successive
///                   frames over their event stamps through a first-order low-pass at velocity_cutoff_hz
///                   (teleop/stamped_velocity.h).
///   rate mode:      v_MH,i = speed·u_db,i, held over the interval to the next Read and integrated,
///                   p_MH ← clamp(p_MH + v_MH·Δt, workspace) (starting at the workspace centre); an axis pressed
///                   against the workspace boundary reports v_MH,i = 0.
/// An unmapped axis (code kEvdevNone) stays at the workspace centre (position) or at rest (rate).
/// Buttons: EV_KEY value ≠ 0 (1 press, 2 autorepeat) holds the button, 0 releases it; the first mapped code is
/// teleop::kButtonPrimary, the second kButtonSecondary.
///
/// Read status: kOk when a frame arrived since the previous Read (in rate mode always, since the hand moves while a
/// deflection is held; the first Read too: the state read at open is a reading), kStale otherwise,
/// kDisconnected from the Read that finds the device gone (unplugged: ENODEV; end of file of a pipe; any other read
/// error) on, with the last position kept and v_MH = 0.
///
/// Real-time contract: the constructor opens and checks the device (the only place that allocates or throws); Read
/// reads what is pending with non-blocking read(2) calls (at most kMaxReadsPerCall of kBufferEvents records each,
/// so a flood cannot hold the loop), never blocks, never allocates, and keeps a record split across two reads.
/// One thread calls Read. Units: SI (m, m/s, s).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "teleop/device_limits.h"
#include "teleop/haptic_driver.h"
#include "teleop/stamped_velocity.h"

namespace nanoteleop::devices {

/// An axis or button code that is not mapped.
inline constexpr int kEvdevNone = -1;

enum class EvdevMode { kPosition, kRate };
/// "position" | "rate".
std::string_view EvdevModeName(EvdevMode mode) noexcept;
/// Throws common::ValidationError `EvdevParams.mode ("<name>") must be one of position, rate`.
EvdevMode ParseEvdevMode(std::string_view name);

/// One hand axis (x, y or z of M): the EV_ABS code it follows and whether it is inverted.
struct EvdevAxis {
  int code = kEvdevNone;
  bool inverted = false;
};

/// "ABS_X -ABS_Y none": three whitespace-separated axes for x, y, z of M, each an EV_ABS name (ABS_X … ABS_RZ,
/// ABS_THROTTLE, ABS_RUDDER, ABS_WHEEL, ABS_GAS, ABS_BRAKE, ABS_HAT0X … ABS_HAT3Y), a code (0 … 63) or `none`, a
/// leading '-' inverting it; no code twice. Throws common::ValidationError `EvdevParams.axes ("<text>") must be
/// <rule>`.
std::array<EvdevAxis, 3> ParseEvdevAxes(std::string_view text);
/// "BTN_0 BTN_1": the EV_KEY codes of the primary and the secondary button, each a name (BTN_0 … BTN_9, BTN_LEFT,
/// BTN_RIGHT, BTN_MIDDLE, BTN_TRIGGER, BTN_THUMB, BTN_THUMB2, BTN_TOP, BTN_SOUTH, BTN_EAST, BTN_NORTH, BTN_WEST), a
/// code (0 … 767) or `none`; not the same code twice. Throws common::ValidationError `EvdevParams.buttons …`.
std::array<int, 2> ParseEvdevButtons(std::string_view text);
/// The name ParseEvdevAxes reads for an EV_ABS code ("ABS_X"), its number for a code without a name.
std::string EvdevAxisName(int code);

struct EvdevParams {
  std::string path = "/dev/input/event0";  ///< the event device
  /// How an error at open names the path: the scenario key when a builder filled the params.
  std::string path_key = "EvdevParams.path";
  EvdevMode mode = EvdevMode::kPosition;
  std::array<EvdevAxis, 3> axes = {{{0, false}, {1, false}, {2, false}}};  ///< x, y, z of M: ABS_X, ABS_Y, ABS_Z
  double dead_band = 0.05;             ///< fraction of the half range cut out around the centre, [0, 1)
  double speed = 0.05;                 ///< m/s, hand speed at full deflection (rate mode), > 0
  std::array<int, 2> buttons = {0x100, 0x101};  ///< EV_KEY codes of primary, secondary: BTN_0, BTN_1
  double velocity_cutoff_hz = 50.0;    ///< Hz, of the position mode's velocity estimate, > 0
  teleop::HapticDeviceLimits limits;   ///< reported by limits(); its workspace is where p_MH goes

  /// Throws common::ValidationError naming the field (`EvdevParams.dead_band (1) must be in [0, 1)`).
  void ValidateOrThrow() const;
};

/// An axis's range and value as EVIOCGABS reports them (struct input_absinfo).
struct EvdevAxisRange {
  int minimum = -1;
  int maximum = 1;
  int value = 0;  ///< the value at open: the first reading
  int flat = 0;   ///< the device's dead band around the centre, in raw units
};

struct EvdevCounters {
  std::uint64_t events = 0;          ///< records decoded
  std::uint64_t frames = 0;          ///< SYN_REPORTs that took effect
  std::uint64_t dropped_frames = 0;  ///< SYN_DROPPEDs (the kernel's buffer overran)
};

class EvdevDriver final : public teleop::HapticDriver {
 public:
  static constexpr std::size_t kBufferEvents = 64;
  static constexpr int kMaxReadsPerCall = 8;
  /// sizeof(struct input_event) on a 64-bit Linux (checked where <linux/input.h> is included).
  static constexpr std::size_t kEventBytes = 24;

  /// Validates `params`, opens `params.path` read-only and non-blocking, checks that it is an input device with
  /// the mapped axes and buttons, and reads the axes' ranges (EVIOCGABS) and the buttons held (EVIOCGKEY). Event
  /// stamps are asked for on CLOCK_MONOTONIC (EVIOCSCLOCKID). Throws common::IoError when the device cannot be
  /// opened or is not an input device, common::ValidationError when it lacks a mapped axis or button, each
  /// `<path_key> (<path>): <cause>`, e.g. `device.evdev.path (/dev/input/event9): no such device`.
  explicit EvdevDriver(const EvdevParams& params);
  /// Adopts `fd` (closed by the destructor, or by the constructor when it throws): any readable descriptor carrying struct input_event records — a pipe,
  /// a socket, a file — with the axes' ranges given as EVIOCGABS would report them (one per axis of params.axes), so
  /// the decoding runs without a kernel device. No ioctl is made; after a SYN_DROPPED the state is not read back.
  EvdevDriver(const EvdevParams& params, int fd, const std::array<EvdevAxisRange, 3>& ranges);
  ~EvdevDriver() override;
  EvdevDriver(const EvdevDriver&) = delete;
  EvdevDriver& operator=(const EvdevDriver&) = delete;

  std::string_view name() const noexcept override { return name_; }
  const teleop::HapticDeviceLimits& limits() const noexcept override { return params_.limits; }
  bool renders_force() const noexcept override { return false; }
  /// ReadAt on the steady clock (CLOCK_MONOTONIC, s).
  teleop::HapticDriverStatus Read(teleop::HapticDriverReading& reading) noexcept override;
  /// Does nothing: the device has no actuator.
  void WriteForce(const Eigen::Vector3d& f_M) noexcept override;

  /// Read with the time given (s, never earlier than the previous call's): drains the pending events and fills
  /// `reading` (time_s = now_s).
  teleop::HapticDriverStatus ReadAt(double now_s, teleop::HapticDriverReading& reading) noexcept;

  const std::array<EvdevAxisRange, 3>& ranges() const noexcept { return ranges_; }
  const EvdevCounters& counters() const noexcept { return counters_; }

 private:
  struct Opened {
    int fd = -1;
    std::array<EvdevAxisRange, 3> ranges{};
  };
  static Opened Open(const EvdevParams& params);
  EvdevDriver(const EvdevParams& params, const Opened& opened, bool is_device);

  struct Frame {
    std::array<int, 3> raw{};     // mapped axes' raw values
    std::uint32_t buttons = 0;    // teleop::HapticButton bits
  };

  void Decode(const unsigned char* record) noexcept;
  bool Drain() noexcept;  // false once the device is gone
  void Resync() noexcept;
  Eigen::Vector3d Deflection() const noexcept;

  EvdevParams params_;
  std::string name_;
  int fd_ = -1;
  bool is_device_ = false;  // ioctls allowed (opened by path)
  std::array<EvdevAxisRange, 3> ranges_{};
  Frame pending_;
  Frame current_;
  bool dropping_ = false;
  bool new_frame_ = true;  // the state at open counts as the first reading
  double frame_stamp_s_ = 0.0;
  bool disconnected_ = false;
  bool has_read_ = false;
  double last_read_s_ = 0.0;
  Eigen::Vector3d p_MH_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_MH_ = Eigen::Vector3d::Zero();
  teleop::StampedVelocityEstimator velocity_;
  std::array<unsigned char, kBufferEvents * kEventBytes> buffer_{};
  std::size_t buffered_ = 0;
  EvdevCounters counters_;
};

}  // namespace nanoteleop::devices
