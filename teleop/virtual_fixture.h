#pragma once
/// Virtual fixtures (docs/models.md §10.4) defined in SLAVE (nano) coordinates and rendered on the master.
///
/// A fixture is a geometric constraint on the tip: a pushing line, a polyline path, or a forbidden half-space
/// (e.g. "no indentation deeper than 1 nm"). Its stiffness K and damping B are given at the tip scale (N/m,
/// N·s/m), like a physical spring acting on the tip. Per tick (noexcept, no allocation):
///   1. Map the handle to the slave: p_S = α_p∘p_MH + p_ST_offset, v_S = α_p∘v_MH (the commanded tip, so the fixture
///      is felt without the communication delay; `RenderAtSlave` also accepts measured p_ST, v_ST).
///   2. Fixture force at the tip scale, f_S:
///      guidance (impedance):   f_S = −K·(p_S − Proj(p_S)) − B·v_⊥,  v_⊥ = (I − d·dᵀ)·v_S  (d: local path direction);
///      forbidden half-space:   penetration p = max(0, −(p_S − p_0)·n) with n the unit normal pointing into the
///                              ALLOWED side; f_S = K·p·n − B·min(0, v_S·n)·n while p > 0 (damping only on the way
///                              in). This is §10.4's F = −K·p·n written with n pointing out of the forbidden region.
///   3. Render: f_A_M = α_f∘f_S, the same force scaling as the tip force (f_A_M = α_f∘f_T_S).
/// Derivation of the felt impedance: ∂f_A/∂p_MH = diag(α_f)·∂f_S/∂p_S·diag(α_p) = −diag(α_f)·K·P_⊥·diag(α_p), so for
/// isotropic scales the hand feels K_M = α_f·α_p·K (N/m) and B_M = α_f·α_p·B — the impedance scale of V15. With the
/// §12 factors (α_p = 1e-6, α_f = 1e8) a 0.2 N/m tip-scale fixture is felt as 20 N/m. Choose K from a desired
/// felt stiffness with `CalcTipScaleStiffness` (and keep α_f·α_p·K under the device's passivity bound 2b/T).
/// Anisotropic scales make the felt constraint anisotropic; the geometry (projection) stays exact in S.
///
/// Admittance-type guidance (Bettini/Marayong/Okamura/Hager): the operator's hand force mapped to the tip scale,
/// f_S = f_H_M/α_f, is split along the preferred direction δ: f_δ = D·f_S with D = δδᵀ/(δᵀδ), f_τ = f_S − f_δ, and
///   v_S = c·(f_δ + c_τ·f_τ),   v_M = v_S/α_p  (c: admittance at the tip scale, m/(N·s); c_τ ∈ [0,1], 0 = hard
///   fixture, 1 = no fixture).

#include <Eigen/Core>
#include <array>

#include "scaling/scale_factors.h"

namespace nanoteleop::teleop {

struct LineGuidanceFixture {
  Eigen::Vector3d point_S = Eigen::Vector3d::Zero();  ///< a point of the line, m
  Eigen::Vector3d direction_S = Eigen::Vector3d::UnitX();  ///< direction (normalised at validation), any length > 0
  double stiffness = 0.2;   ///< K, N/m at the tip scale, >= 0
  double damping = 0.0;     ///< B, N·s/m at the tip scale, >= 0
  void ValidateOrThrow() const;
};

struct PathGuidanceFixture {
  static constexpr int kMaxVertices = 32;
  std::array<Eigen::Vector3d, kMaxVertices> vertices_S{};  ///< polyline vertices, m
  int vertex_count = 0;                                    ///< in [2, kMaxVertices]; consecutive vertices distinct
  double stiffness = 0.2;   ///< N/m at the tip scale
  double damping = 0.0;     ///< N·s/m at the tip scale
  void ValidateOrThrow() const;
};

struct HalfSpaceFixture {
  Eigen::Vector3d point_S = Eigen::Vector3d::Zero();      ///< a point on the boundary plane, m
  Eigen::Vector3d normal_S = Eigen::Vector3d::UnitZ();     ///< into the allowed side (normalised at validation)
  double stiffness = 0.2;   ///< N/m at the tip scale
  double damping = 0.0;     ///< N·s/m at the tip scale
  void ValidateOrThrow() const;
};

struct AdmittanceGuidance {
  Eigen::Vector3d direction_S = Eigen::Vector3d::UnitX();  ///< δ (any length > 0)
  double admittance = 1e-3;     ///< c, m/(N·s) at the tip scale, > 0
  double off_path_ratio = 0.0;  ///< c_τ in [0, 1]
  void ValidateOrThrow() const;
};

struct FixtureForce {
  Eigen::Vector3d f_S = Eigen::Vector3d::Zero();    ///< fixture force at the tip scale, N
  Eigen::Vector3d f_A_M = Eigen::Vector3d::Zero();  ///< rendered master force, N
  double deviation_m = 0.0;  ///< distance to the path, or penetration depth, m (slave scale)
  bool active = false;       ///< half-space: penetrating; guidance: deviation > 0
};

/// Maps between master and slave and renders fixtures. Constructed once (validates scales); const and shareable.
class VirtualFixtureRenderer {
 public:
  VirtualFixtureRenderer(const scaling::ScaleFactors& scales, const Eigen::Vector3d& p_ST_offset);

  FixtureForce RenderAtSlave(const LineGuidanceFixture& fixture, const Eigen::Vector3d& p_S,
                             const Eigen::Vector3d& v_S) const noexcept;
  FixtureForce RenderAtSlave(const PathGuidanceFixture& fixture, const Eigen::Vector3d& p_S,
                             const Eigen::Vector3d& v_S) const noexcept;
  FixtureForce RenderAtSlave(const HalfSpaceFixture& fixture, const Eigen::Vector3d& p_S,
                             const Eigen::Vector3d& v_S) const noexcept;

  /// Maps the handle to the slave (p_S = α_p∘p_MH + offset, v_S = α_p∘v_MH) and renders.
  template <typename Fixture>
  FixtureForce RenderOnMaster(const Fixture& fixture, const Eigen::Vector3d& p_MH,
                              const Eigen::Vector3d& v_MH) const noexcept {
    return RenderAtSlave(fixture, scales_.slave_meters_per_master_meter.cwiseProduct(p_MH) + p_ST_offset_,
                         scales_.slave_meters_per_master_meter.cwiseProduct(v_MH));
  }

  /// Admittance guidance: returns the master-scale velocity command v_M for the hand force f_H_M (and writes the
  /// slave-scale velocity v_S if non-null).
  Eigen::Vector3d CalcGuidedMasterVelocity(const AdmittanceGuidance& guidance, const Eigen::Vector3d& f_H_M,
                                           Eigen::Vector3d* v_S = nullptr) const noexcept;

  const scaling::ScaleFactors& scales() const noexcept { return scales_; }

 private:
  const scaling::ScaleFactors scales_;
  const Eigen::Vector3d p_ST_offset_;
};

/// K at the tip scale that is felt as `felt_stiffness` (N/m at the hand) along `axis` (0, 1, 2): K_M/(α_f·α_p).
double CalcTipScaleStiffness(double felt_stiffness, const scaling::ScaleFactors& scales, int axis);

}  // namespace nanoteleop::teleop
