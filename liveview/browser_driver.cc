#include "liveview/browser_driver.h"

#include <chrono>

#include "common/validation.h"

namespace nanoteleop::liveview {
namespace {

double SteadyNow_s() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void BrowserDriverProfile::ValidateOrThrow() const {
  limits.ValidateOrThrow();
  common::Validator("BrowserDriverProfile").Positive("velocity_cutoff_Hz", velocity_cutoff_Hz, "Hz");
}

BrowserDriver::BrowserDriver(const BrowserDriverProfile& profile)
    : profile_(profile), velocity_(profile.velocity_cutoff_Hz) {
  profile_.ValidateOrThrow();
  const scaling::WorkspaceBox& box = profile_.limits.workspace;
  last_read_.p_MH = 0.5 * (box.lower + box.upper);
  last_read_.time_s = SteadyNow_s();
}

teleop::HapticDriverStatus BrowserDriver::Read(teleop::HapticDriverReading& reading) noexcept {
  std::uint64_t version = 0;
  const Hand newest = newest_.Load(&version);
  if (version == last_version_) {
    reading = last_read_;
    return teleop::HapticDriverStatus::kStale;
  }
  last_version_ = version;
  last_read_.time_s = newest.time_s;
  last_read_.p_MH = Eigen::Vector3d(newest.p_MH[0], newest.p_MH[1], newest.p_MH[2]);
  last_read_.v_MH = Eigen::Vector3d(newest.v_MH[0], newest.v_MH[1], newest.v_MH[2]);
  last_read_.buttons = newest.buttons;
  reading = last_read_;
  return teleop::HapticDriverStatus::kOk;
}

void BrowserDriver::Submit(const std::array<double, 3>& p_M, std::uint32_t buttons) noexcept {
  const scaling::WorkspaceBox& box = profile_.limits.workspace;
  Hand hand;
  hand.time_s = SteadyNow_s();
  const Eigen::Vector3d p = Eigen::Vector3d(p_M[0], p_M[1], p_M[2]).cwiseMax(box.lower).cwiseMin(box.upper);
  const Eigen::Vector3d& v = velocity_.Update(hand.time_s, p);
  for (int i = 0; i < 3; ++i) {
    hand.p_MH[i] = p[i];
    hand.v_MH[i] = v[i];
  }
  hand.buttons = buttons;
  newest_.Store(hand);
}

}  // namespace nanoteleop::liveview
