#pragma once
/// The per-tick maps between master and slave of scaled bilateral teleoperation (docs/models.md §9.1, §9.3(a)).
///
/// Position (master → slave command), per axis i, frames as in scaling/workspace_box.h:
///   p̄_MH   = clamp_M(p_MH)                              (master workspace limits; flag per axis)
///   p_ST,c = clamp_S(o_S + α_p ∘ p̄_MH)                  (slave workspace limits; flag per axis)
/// with o_S the offset (m, in S) of the current engagement. Indexing (clutch): while the clutch is disengaged the
/// command holds its last value; on re-engagement the offset is re-anchored, o_S = p_ST,last − α_p ∘ p̄_MH, so the
/// slave continues from where it stopped (no jump) and the master can be recentred in its workspace ("large slow
/// position errors go unnoticed", book ch. 3, so indexing does not disturb the operator).
/// Velocity: v_ST = α_p ∘ v_MH while engaged, 0 while holding. Inverse: p_MH = (p_ST − o_S) ⊘ α_p.
/// Force (slave → master):
///   f_H_M = shape(α_f ∘ f_T_S)     (compression and saturation, scaling/force_shaping.h)
/// Sign: f_H_M = +α_f·f_T_S (z away from the sample on both sides): repulsion pushes the hand back, adhesion pulls
/// it in. Derived: impedance scale α_f∘α_p (felt N/m per tip N/m), power scale α_f⊘α_p (V15).
/// Units: positions m, velocities m/s, forces N, α dimensionless. Validity: any finite input.
/// State (offset, engaged flag, last command) lives in `ScalingMapState`, owned by the caller; the map is constant.
/// Per-tick functions are noexcept and allocate nothing; they return `ScalingStatus`.

#include <cstdint>

#include <Eigen/Core>

#include "scaling/force_shaping.h"
#include "scaling/scale_factors.h"
#include "scaling/workspace_box.h"

namespace nanoteleop::scaling {

enum class ScalingStatus : std::uint8_t {
  kOk = 0,
  kHolding,          ///< Clutch disengaged: the slave command holds its last value.
  kClamped,          ///< A workspace limit (master or slave side) or the force limit was active.
  kNonFiniteInput,   ///< NaN/inf input; nothing was updated, outputs untouched.
};

struct ScalingMapParams {
  ScaleFactors scale_factors;  ///< α_p, α_f per axis (§12 defaults).
  /// Limits on p_MH (m, in M). Default: an Omni-class desktop device, ±80 × ±60 × ±35 mm [L, approximate].
  WorkspaceBox master_workspace{};
  /// Limits on p_ST (m, in S, origin at the centre of stage travel). Default: the §12 stage, 100 µm XY, 10 µm Z.
  WorkspaceBox slave_workspace{Eigen::Vector3d(-50e-6, -50e-6, -5e-6), Eigen::Vector3d(50e-6, 50e-6, 5e-6)};
  ForceShapingParams force_shaping{};

  /// Messages read "scaling_map.slave_workspace.upper.z (…) must be >= lower.z (…)".
  void ValidateOrThrow() const;
};

/// Caller-owned state of one teleoperation session.
struct ScalingMapState {
  bool engaged = true;                                       ///< Clutch state at the last call.
  Eigen::Vector3d offset_S = Eigen::Vector3d::Zero();        ///< o_S, m, in S.
  Eigen::Vector3d last_p_ST = Eigen::Vector3d::Zero();       ///< Last commanded p_ST, m, in S.
};

struct PositionCommand {
  Eigen::Vector3d p_ST = Eigen::Vector3d::Zero();  ///< Commanded tip position, m, in S.
  Eigen::Vector3d v_ST = Eigen::Vector3d::Zero();  ///< Commanded tip velocity, m/s, in S (0 while holding).
  std::uint8_t master_clamped_axes = 0;            ///< kAxis* mask of p_MH outside the master workspace.
  std::uint8_t slave_clamped_axes = 0;             ///< kAxis* mask of the command outside the slave workspace.
};

struct ForceCommand {
  Eigen::Vector3d f_H_M = Eigen::Vector3d::Zero();  ///< Force to render at the handle, N, in M.
  bool compressed = false;                          ///< Compression beyond the knee was active.
  std::uint8_t saturated_axes = 0;                  ///< kAxis* mask of saturated axes.
};

class ScalingMap {
 public:
  /// Validates (throws common::ValidationError).
  explicit ScalingMap(const ScalingMapParams& params);

  /// A state that maps p_MH0 onto p_ST0 (both clamped into their workspaces), engaged.
  ScalingMapState MakeAnchoredState(const Eigen::Vector3d& p_MH0, const Eigen::Vector3d& p_ST0) const noexcept;

  /// One tick of the position map (header comment). `engage` = clutch pressed (true = coupled).
  /// Returns kNonFiniteInput (state and command untouched), kHolding, kClamped or kOk.
  ScalingStatus MapPosition(const Eigen::Vector3d& p_MH, const Eigen::Vector3d& v_MH, bool engage,
                            ScalingMapState* state, PositionCommand* command) const noexcept;

  /// Inverse position map p_MH = (p_ST − o_S) ⊘ α_p (m, in M), without clamping: where the master would have to be
  /// to command p_ST in the current engagement (e.g. the slave position reflected for a virtual coupling).
  Eigen::Vector3d CalcMasterPosition(const ScalingMapState& state, const Eigen::Vector3d& p_ST) const noexcept;

  /// v_MH = v_ST ⊘ α_p (m/s, in M).
  Eigen::Vector3d CalcMasterVelocity(const Eigen::Vector3d& v_ST) const noexcept;

  /// f_H_M = shape(α_f ∘ f_T_S). Returns kNonFiniteInput (command untouched), kClamped (saturated) or kOk.
  ScalingStatus MapForce(const Eigen::Vector3d& f_T_S, ForceCommand* command) const noexcept;

  /// Inverse of the unsaturated force map: f_T_S = decompress(f_H_M) ⊘ α_f (N, in S).
  Eigen::Vector3d CalcTipForce(const Eigen::Vector3d& f_H_M) const noexcept;

  /// α_f∘α_p per axis (felt stiffness per tip stiffness) and α_f⊘α_p (master power per slave power).
  Eigen::Vector3d ImpedanceScale() const { return params_.scale_factors.ImpedanceScale(); }
  Eigen::Vector3d PowerScale() const { return params_.scale_factors.PowerScale(); }

  const ScalingMapParams& params() const { return params_; }

 private:
  ScalingMapParams params_;
};

}  // namespace nanoteleop::scaling
