#pragma once
/// Shaping of the scaled force before it is rendered at the handle: compression, then saturation.
///
/// Input: the scaled force F = α_f ∘ f_T_S in the master frame M (N). Output: f_H_M (N).
/// 1. Compression acts on the magnitude |F| (Euclidean norm) and keeps the direction F/|F|, so a 1-D force is
///    compressed symmetrically for push and pull. With knee F_k > 0, for |F| ≤ F_k the force passes unchanged;
///    beyond the knee
///      linear:       |F|_out = F_k + s·(|F| − F_k),                     0 < s ≤ 1 (slope beyond the knee)
///      logarithmic:  |F|_out = F_k + F_s·ln(1 + (|F| − F_k)/F_s),       F_s > 0 (N)
///    Both maps are continuous at the knee, strictly increasing (monotone: a larger tip force always feels larger,
///    so the operator still discriminates forces beyond the knee), and invertible (`CalcDecompressedMagnitude`).
///    The logarithmic map is also C¹ at the knee (slope 1 on both sides) and its slope 1/(1 + (|F| − F_k)/F_s)
///    decays, i.e. Weber-like: equal force ratios beyond the knee give roughly equal felt increments
///    (docs/models.md §9.5 step 2 "compress the force, e.g. logarithmic force mapping" [R]).
/// 2. Saturation to the device's maximum force:
///      per axis: each component clamped to ±F_max,i (changes direction when one axis saturates);
///      by norm:  F ← F·min(1, F_max/|F|) (preserves direction; what a device publishing one force limit does).
/// Units: all forces N, slope dimensionless. Validity: any finite input; non-finite input is reported by callers.
/// Defaults: no compression, saturation by norm at the §12 master's peak force 3 N.

#include <cstdint>

#include <Eigen/Core>

#include "scaling/workspace_box.h"  // kAxis* masks

namespace nanoteleop::scaling {

enum class ForceCompression : std::uint8_t {
  kNone = 0,
  kLinear,       ///< F_k + s·(|F| − F_k) beyond the knee.
  kLogarithmic,  ///< F_k + F_s·ln(1 + (|F| − F_k)/F_s) beyond the knee.
};

enum class ForceSaturation : std::uint8_t {
  kNone = 0,
  kPerAxis,  ///< |F_i| ≤ max_force_per_axis_i.
  kNorm,     ///< |F| ≤ max_force_norm, direction kept.
};

struct ForceShapingParams {
  ForceCompression compression = ForceCompression::kNone;
  double knee_force = 1.0;           ///< F_k, N (master side), > 0 when compression is on.
  double linear_slope = 0.25;        ///< s, dimensionless, in (0, 1].
  double log_scale_force = 0.5;      ///< F_s, N, > 0.
  ForceSaturation saturation = ForceSaturation::kNorm;
  Eigen::Vector3d max_force_per_axis{3.0, 3.0, 3.0};  ///< N, > 0 per axis (kPerAxis).
  double max_force_norm = 3.0;       ///< N, > 0 (kNorm). §12 master peak force.

  /// Messages read "force_shaping.knee_force (0 N) must be > 0".
  void ValidateOrThrow() const;
};

/// |F|_out for a magnitude |F| ≥ 0 (N) under the compression law (header comment). noexcept, no allocation.
double CalcCompressedMagnitude(const ForceShapingParams& params, double magnitude) noexcept;

/// Inverse of CalcCompressedMagnitude (N): the uncompressed magnitude that renders as `compressed`.
double CalcDecompressedMagnitude(const ForceShapingParams& params, double compressed) noexcept;

struct ShapedForce {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N, after compression and saturation.
  bool compressed = false;                          ///< |F| was beyond the knee.
  std::uint8_t saturated_axes = 0;                  ///< kAxis* mask (kNorm: all nonzero axes when the norm clipped).
};

/// Compression, then saturation, of `force` (N). noexcept, no allocation.
ShapedForce ShapeForce(const ForceShapingParams& params, const Eigen::Vector3d& force) noexcept;

}  // namespace nanoteleop::scaling
