#pragma once
/// Axis-aligned workspace box of one side of the teleoperator, and the frames of scaled teleoperation.
///
/// Frames (monogram notation, docs/conventions.md "Naming"):
///   M  master base frame: fixed to the haptic device's base, origin at the device's home pose;
///   H  handle frame: the point of the stylus/knob the hand holds;
///   S  stage frame: fixed to the piezo stage, origin at the centre of travel of the stage;
///   T  tip frame: the AFM tip apex.
///   p_MH = position of H measured from M, expressed in M (m); p_ST = position of T from S, in S (m);
///   f_T_S = force on the tip T, expressed in S (N); f_H_M = force rendered on the handle H, expressed in M (N).
/// The axes of M and S are aligned and z points away from the sample on both sides, so a repulsive tip force
/// (f_T_S.z > 0) pushes the hand up and adhesion (f_T_S.z < 0) pulls it down (docs/models.md §9.3(a)).
///
/// `WorkspaceBox` is the set {p : lower ≤ p ≤ upper} per axis (m). Clamping projects onto the box axis by axis and
/// reports which axes were clamped (bit i set for axis i: 1 = x, 2 = y, 4 = z).

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace nanoteleop::scaling {

/// Bit masks of clamped or saturated axes.
inline constexpr std::uint8_t kAxisX = 1;
inline constexpr std::uint8_t kAxisY = 2;
inline constexpr std::uint8_t kAxisZ = 4;

struct WorkspaceBox {
  Eigen::Vector3d lower{-0.08, -0.06, -0.035};  ///< m, per axis.
  Eigen::Vector3d upper{0.08, 0.06, 0.035};     ///< m, per axis; upper ≥ lower.

  /// A box centred on the origin with half-extents `half` (m).
  static WorkspaceBox Centered(const Eigen::Vector3d& half) { return {-half, half}; }

  /// upper − lower per axis, m.
  Eigen::Vector3d Extent() const { return upper - lower; }

  bool Contains(const Eigen::Vector3d& p) const noexcept {
    return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
  }

  /// Projects `*p` onto the box; returns the mask of axes that were outside (0 = already inside).
  /// NaN components are left untouched and not flagged (callers check finiteness first).
  std::uint8_t Clamp(Eigen::Vector3d* p) const noexcept {
    std::uint8_t mask = 0;
    for (int i = 0; i < 3; ++i) {
      if ((*p)[i] < lower[i]) {
        (*p)[i] = lower[i];
        mask = static_cast<std::uint8_t>(mask | (1u << i));
      } else if ((*p)[i] > upper[i]) {
        (*p)[i] = upper[i];
        mask = static_cast<std::uint8_t>(mask | (1u << i));
      }
    }
    return mask;
  }

  /// Throws common::ValidationError unless all bounds are finite and upper ≥ lower per axis, naming the box:
  /// "<struct_name>.upper.z (-1 mm) must be >= lower.z (1 mm)".
  void ValidateOrThrow(std::string_view struct_name) const;
};

}  // namespace nanoteleop::scaling
