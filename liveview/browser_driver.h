#pragma once
/// The `browser` device (docs/live.md "Browser view"): the mouse or trackpad on the browser view's page as a 2-D/3-D
/// hand, for anyone without a haptic device. A drag in the scene moves the hand in x/y, shift-drag or the wheel in
/// z; the page sends each new hand position over the WebSocket (a "hand" message), the server's connection thread
/// hands it to Submit, and the haptic loop's Read returns the newest through a common::LatestValue: the loop never
/// waits for the page. Input only: renders_force() is false (the page shows the felt force instead) and WriteForce
/// keeps nothing.
///
/// Limits from the profile (BrowserDriverProfile): the workspace bounds the hand (Submit clamps each axis onto it;
/// the page drags within it), the force and stiffness limits are what the loop limits its force to, as for any
/// device (assembly/device_setup.h builds them from a scenario's master.* keys). Frames and units as
/// teleop/haptic_driver.h: p_MH in the device base frame M, m; the velocity is teleop::StampedVelocityEstimator's
/// over the positions the page sent and their steady-clock times (teleop/stamped_velocity.h; 0 for the first).

#include <array>
#include <cstdint>
#include <string_view>

#include "common/latest_value.h"
#include "teleop/device_limits.h"
#include "teleop/haptic_driver.h"
#include "teleop/stamped_velocity.h"

namespace nanoteleop::liveview {

struct BrowserDriverProfile {
  teleop::HapticDeviceLimits limits{};  ///< the workspace of the hand and the limits the loop applies
  double velocity_cutoff_Hz = 50.0;     ///< Hz, the velocity low-pass (scenario key device.velocity_cutoff)
  /// Messages read "BrowserDriverProfile.velocity_cutoff_Hz (0 Hz) must be > 0".
  void ValidateOrThrow() const;
};

class BrowserDriver final : public teleop::HapticDriver {
 public:
  /// Validates the profile (common::ValidationError naming the field). The hand starts at the workspace's centre.
  explicit BrowserDriver(const BrowserDriverProfile& profile = {});

  std::string_view name() const noexcept override { return "browser"; }
  const teleop::HapticDeviceLimits& limits() const noexcept override { return profile_.limits; }
  bool renders_force() const noexcept override { return false; }
  /// kOk with the newest hand the page sent since the last Read, kStale (the same values) when none came.
  teleop::HapticDriverStatus Read(teleop::HapticDriverReading& reading) noexcept override;
  void WriteForce(const Eigen::Vector3d&) noexcept override {}

  /// A hand position from the page (p_M in m, in M; buttons as teleop::HapticButton bits), clamped onto the
  /// workspace. One writer: the server's connection thread. noexcept, no allocation.
  void Submit(const std::array<double, 3>& p_M, std::uint32_t buttons) noexcept;

 private:
  // A reading as a plain record (the cell holds trivially copyable values only).
  struct Hand {
    double time_s = 0.0;
    std::array<double, 3> p_MH{};
    std::array<double, 3> v_MH{};
    std::uint32_t buttons = 0;
  };

  BrowserDriverProfile profile_;
  common::LatestValue<Hand> newest_;
  teleop::StampedVelocityEstimator velocity_;  // the writer's
  std::uint64_t last_version_ = 0;                // the reader's
  teleop::HapticDriverReading last_read_{};       // the reader's
};

}  // namespace nanoteleop::liveview
