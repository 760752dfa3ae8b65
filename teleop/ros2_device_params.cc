#include "teleop/ros2_device_params.h"

#include <algorithm>

#include "common/error.h"
#include "common/validation.h"

namespace nanoteleop::teleop {

void Ros2DeviceParams::ValidateOrThrow() const {
  const bool printable = std::all_of(frame_id.begin(), frame_id.end(), [](char c) { return c > ' ' && c < 127; });
  if (frame_id.empty() || frame_id.size() > 255 || !printable) {
    throw common::ValidationError("Ros2DeviceParams.frame_id (\"" + frame_id +
                                  "\") must be 1 to 255 printable ASCII characters without spaces");
  }
  const common::Validator v("Ros2DeviceParams");
  v.Require(force_sign == 1.0 || force_sign == -1.0, "force_sign", force_sign, "", "+1 or -1");
  v.Positive("timeout_s", timeout_s, "s");
  v.Positive("velocity_cutoff_hz", velocity_cutoff_hz, "Hz");
  limits.ValidateOrThrow();
}

}  // namespace nanoteleop::teleop
