#include "teleop/controller.h"

#include <cmath>
#include <string>

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::teleop {

namespace {

constexpr const char* kAxes[] = {"x", "y", "z"};

void CheckVector(const common::Validator& v, const std::string& field, const Eigen::Vector3d& value,
                 std::string_view unit, bool strictly_positive) {
  for (int i = 0; i < 3; ++i) {
    const std::string name = field + "." + kAxes[i];
    if (strictly_positive) v.Positive(name, value[i], unit);
    else v.NonNegative(name, value[i], unit);
  }
}

bool AllFinite(const MasterMeasurement& m) {
  return m.p_MH.allFinite() && m.v_MH.allFinite() && std::isfinite(m.timestamp_s) &&
         (!m.has_handle_force || m.f_H_M.allFinite());
}
bool AllFinite(const SlaveFeedback& s) {
  return AsEigen(s.p_ST).allFinite() && AsEigen(s.v_ST).allFinite() && AsEigen(s.f_T_S).allFinite() &&
         std::isfinite(s.timestamp_s);
}

ControllerStatus Worse(ControllerStatus a, ControllerStatus b) { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }

/// Checks inputs and fills the position reference shared by every law. Returns false (output = safe hold) if the
/// law must not run.
bool BeginTick(const BilateralCommonParams& common, const MasterMeasurement& master, const SlaveFeedback& slave,
               double dt, ControllerOutput* out) {
  const Eigen::Vector3d& alpha_p = common.scales.slave_meters_per_master_meter;
  out->status = ControllerStatus::kOk;
  out->f_A_M.setZero();
  out->slave.f_S_actuator.setZero();
  out->slave.f_S_feedforward.setZero();
  if (!(dt > 0.0) || !std::isfinite(dt) || !AllFinite(master) || !AllFinite(slave)) {
    out->status = ControllerStatus::kInvalidInput;
    out->slave.p_ST_reference = AsEigen(slave.p_ST).allFinite() ? Eigen::Vector3d(AsEigen(slave.p_ST)) : common.p_ST_offset;
    out->slave.v_ST_reference.setZero();
    return false;
  }
  if ((slave.status_flags & kSlaveFault) != 0u) {
    out->status = ControllerStatus::kSlaveFault;
    out->slave.p_ST_reference = AsEigen(slave.p_ST);
    out->slave.v_ST_reference.setZero();
    return false;
  }
  out->slave.p_ST_reference = alpha_p.cwiseProduct(master.p_MH) + common.p_ST_offset;
  out->slave.v_ST_reference = alpha_p.cwiseProduct(master.v_MH);
  if (common.stale_feedback_timeout_s > 0.0 &&
      master.timestamp_s - slave.timestamp_s > common.stale_feedback_timeout_s) {
    out->status = ControllerStatus::kStaleFeedback;
  }
  return true;
}

void EndTick(const BilateralCommonParams& common, ControllerOutput* out) {
  if (common.max_master_force_N > 0.0) {
    const double limit = common.max_master_force_N;
    bool clamped = false;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(out->f_A_M[i]) > limit) {
        out->f_A_M[i] = std::copysign(limit, out->f_A_M[i]);
        clamped = true;
      }
    }
    if (clamped) out->status = Worse(out->status, ControllerStatus::kSaturated);
  }
}

/// Slave position and velocity expressed at master scale: (p_ST − offset)/α_p, v_ST/α_p.
Eigen::Vector3d SlaveAtMasterScale(const BilateralCommonParams& common, const WireVector3& p_ST) {
  return (AsEigen(p_ST) - common.p_ST_offset).cwiseQuotient(common.scales.slave_meters_per_master_meter);
}

template <typename Params>
Params Validated(const Params& params) {
  params.ValidateOrThrow();
  return params;
}

constexpr common::NameTable<ControllerKind, 4> kControllerKindNames = {{
    {ControllerKind::kForceReflecting, "force_reflecting"},
    {ControllerKind::kPositionPosition, "position_position"},
    {ControllerKind::kFourChannel, "four_channel"},
    {ControllerKind::kVirtualCoupling, "virtual_coupling"},
}};

constexpr common::NameTable<AccelerationEstimate, 2> kAccelerationEstimateNames = {{
    {AccelerationEstimate::kDifferentiator, "differentiator"},
    {AccelerationEstimate::kObserver, "observer"},
}};

LowPassParams AccelerationFilterParams(const FourChannelParams& p) {
  p.ValidateOrThrow();
  return LowPassParams{p.acceleration_filter_hz, p.sample_period_s, /*prime_with_first_sample=*/true};
}

}  // namespace

// --- names ------------------------------------------------------------------------------------------------------

ControllerKind ParseControllerKind(std::string_view name) {
  return common::ParseName(kControllerKindNames, "controller.kind", name);
}

std::string_view ControllerKindName(ControllerKind kind) noexcept { return common::NameOf(kControllerKindNames, kind); }

AccelerationEstimate ParseAccelerationEstimate(std::string_view name) {
  return common::ParseName(kAccelerationEstimateNames, "four_channel.acceleration_estimate", name);
}

std::string_view AccelerationEstimateName(AccelerationEstimate estimate) noexcept {
  return common::NameOf(kAccelerationEstimateNames, estimate);
}

MasterCommand MakeMasterCommand(std::uint64_t sequence, const MasterMeasurement& master,
                                const ControllerOutput& output) noexcept {
  MasterCommand command;
  command.sequence = sequence;
  command.timestamp_s = master.timestamp_s;
  command.p_MH = ToWire(master.p_MH);
  command.v_MH = ToWire(master.v_MH);
  command.f_H_M = ToWire(master.f_H_M);
  command.p_ST_command = ToWire(output.slave.p_ST_reference);
  command.v_ST_command = ToWire(output.slave.v_ST_reference);
  command.f_S_command = ToWire(output.slave.f_S_feedforward);
  command.flags = master.has_handle_force ? kMasterHandleForceValid : kMasterOk;
  return command;
}

// --- validation ---------------------------------------------------------------------------------------------------

void BilateralCommonParams::ValidateOrThrow(const char* struct_name) const {
  scales.ValidateOrThrow();
  const common::Validator v(struct_name);
  for (int i = 0; i < 3; ++i) v.Finite(std::string("p_ST_offset.") + kAxes[i], p_ST_offset[i], "m");
  v.NonNegative("max_master_force_N", max_master_force_N, "N");
  v.NonNegative("stale_feedback_timeout_s", stale_feedback_timeout_s, "s");
}

void ForceReflectingParams::ValidateOrThrow() const {
  common.ValidateOrThrow("force_reflecting");
  CheckVector(common::Validator("force_reflecting"), "virtual_damping", virtual_damping, "N·s/m", false);
  force_filter.ValidateOrThrow();
}

void PositionPositionParams::ValidateOrThrow() const {
  common.ValidateOrThrow("position_position");
  const common::Validator v("position_position");
  CheckVector(v, "master_stiffness", master_stiffness, "N/m", false);
  CheckVector(v, "master_damping", master_damping, "N·s/m", false);
  CheckVector(v, "slave_stiffness", slave_stiffness, "N/m", true);
  CheckVector(v, "slave_damping", slave_damping, "N·s/m", false);
}

void FourChannelParams::ValidateOrThrow() const {
  common.ValidateOrThrow("four_channel");
  const common::Validator v("four_channel");
  CheckVector(v, "master_mass", master_mass, "kg", false);
  CheckVector(v, "master_damping", master_damping, "N·s/m", false);
  CheckVector(v, "slave_mass", slave_mass, "kg", false);
  CheckVector(v, "slave_damping", slave_damping, "N·s/m", false);
  CheckVector(v, "master_pd_stiffness", master_pd_stiffness, "N/m", false);
  CheckVector(v, "master_pd_damping", master_pd_damping, "N·s/m", false);
  CheckVector(v, "slave_pd_stiffness", slave_pd_stiffness, "N/m", false);
  CheckVector(v, "slave_pd_damping", slave_pd_damping, "N·s/m", false);
  v.Positive("acceleration_filter_hz", acceleration_filter_hz, "Hz");
  v.Positive("sample_period_s", sample_period_s, "s");
  force_filter.ValidateOrThrow();
}

void VirtualCouplingParams::ValidateOrThrow() const {
  common.ValidateOrThrow("virtual_coupling");
  const common::Validator v("virtual_coupling");
  CheckVector(v, "coupling_stiffness", coupling_stiffness, "N/m", false);
  CheckVector(v, "coupling_damping", coupling_damping, "N·s/m", false);
  v.InClosedRange("feedforward_fraction", feedforward_fraction, "", 0.0, 1.0);
  force_filter.ValidateOrThrow();
}

// --- (a) force-reflecting servo -----------------------------------------------------------------------------------

ForceReflectingServo::ForceReflectingServo(const ForceReflectingParams& params)
    : params_(Validated(params)), filter_(params.force_filter) {}

ControllerOutput ForceReflectingServo::Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                                              State* state) const noexcept {
  ControllerOutput out;
  if (!BeginTick(params_.common, master, slave, dt, &out)) return out;
  const Eigen::Vector3d f_hat = filter_.Update(AsEigen(slave.f_T_S), &state->filter);
  out.f_A_M = params_.common.scales.master_newtons_per_tip_newton.cwiseProduct(f_hat) -
              params_.virtual_damping.cwiseProduct(master.v_MH);
  EndTick(params_.common, &out);
  return out;
}

// --- (b) position–position -----------------------------------------------------------------------------------------

PositionPositionController::PositionPositionController(const PositionPositionParams& params)
    : params_(Validated(params)) {}

ControllerOutput PositionPositionController::Update(const MasterMeasurement& master, const SlaveFeedback& slave,
                                                    double dt, State* /*state*/) const noexcept {
  ControllerOutput out;
  if (!BeginTick(params_.common, master, slave, dt, &out)) return out;
  const Eigen::Vector3d& alpha_p = params_.common.scales.slave_meters_per_master_meter;
  const Eigen::Vector3d e_m = SlaveAtMasterScale(params_.common, slave.p_ST) - master.p_MH;
  const Eigen::Vector3d de_m = AsEigen(slave.v_ST).cwiseQuotient(alpha_p) - master.v_MH;
  out.f_A_M = params_.master_stiffness.cwiseProduct(e_m) + params_.master_damping.cwiseProduct(de_m);
  const Eigen::Vector3d e_s = out.slave.p_ST_reference - AsEigen(slave.p_ST);
  const Eigen::Vector3d de_s = out.slave.v_ST_reference - AsEigen(slave.v_ST);
  out.slave.f_S_actuator = params_.slave_stiffness.cwiseProduct(e_s) + params_.slave_damping.cwiseProduct(de_s);
  EndTick(params_.common, &out);
  return out;
}

// --- (c) scaled four-channel -----------------------------------------------------------------------------------------

FourChannelController::FourChannelController(const FourChannelParams& params)
    : params_(Validated(params)), filter_(params.force_filter), acceleration_filter_(AccelerationFilterParams(params)) {}

void FourChannelController::UpdateAccelerations(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                                                State* state, Eigen::Vector3d* a_m_out,
                                                Eigen::Vector3d* a_s_out) const noexcept {
  const Eigen::Vector3d v_s = AsEigen(slave.v_ST);
  const Eigen::Vector3d raw_a_m =
      state->has_previous_master ? Eigen::Vector3d((master.v_MH - state->previous_v_MH) / dt) : Eigen::Vector3d::Zero();
  state->previous_v_MH = master.v_MH;
  state->has_previous_master = true;
  const Eigen::Vector3d a_m = acceleration_filter_.Update(raw_a_m, &state->master_acceleration);
  Eigen::Vector3d a_s = state->slave_acceleration.y;  // held until a new feedback message arrives
  const bool new_feedback = !state->has_previous_slave || slave.sequence != state->previous_slave_sequence;
  if (new_feedback) {
    const double slave_dt = slave.timestamp_s - state->previous_slave_timestamp_s;
    const Eigen::Vector3d raw_a_s = state->has_previous_slave && slave_dt > 0.0
                                        ? Eigen::Vector3d((v_s - state->previous_v_ST) / slave_dt)
                                        : Eigen::Vector3d::Zero();
    a_s = acceleration_filter_.Update(raw_a_s, &state->slave_acceleration);
    state->previous_v_ST = v_s;
    state->previous_slave_timestamp_s = slave.timestamp_s;
    state->previous_slave_sequence = slave.sequence;
    state->has_previous_slave = true;
  }
  *a_m_out = a_m;
  *a_s_out = a_s;
}

ControllerOutput FourChannelController::Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                                               State* state) const noexcept {
  ControllerOutput out;
  if (!BeginTick(params_.common, master, slave, dt, &out)) return out;
  const Eigen::Vector3d& alpha_p = params_.common.scales.slave_meters_per_master_meter;
  const Eigen::Vector3d& alpha_f = params_.common.scales.master_newtons_per_tip_newton;
  const Eigen::Vector3d v_s = AsEigen(slave.v_ST);

  // Accelerations (kDifferentiator only): backward differences, then the first-order low-pass (continuous equivalent
  // s/(s/ω_a + 1)). The observer leaves both model masses out (the slave removes the external force itself).
  const bool differentiate = params_.acceleration_estimate == AccelerationEstimate::kDifferentiator;
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_s = Eigen::Vector3d::Zero();
  if (differentiate) UpdateAccelerations(master, slave, dt, state, &a_m, &a_s);

  const Eigen::Vector3d f_tip = filter_.Update(AsEigen(slave.f_T_S), &state->tip_force_filter);
  // Master: F_a = C_m(v_s/α_p − v_m) + Ẑ_m[v_s]/α_p + α_f·f_T_S  (channels C4 and C2).
  const Eigen::Vector3d e_m = SlaveAtMasterScale(params_.common, slave.p_ST) - master.p_MH;
  const Eigen::Vector3d de_m = v_s.cwiseQuotient(alpha_p) - master.v_MH;
  const Eigen::Vector3d z_m_of_v_s =
      differentiate
          ? Eigen::Vector3d(
                (params_.master_mass.cwiseProduct(a_s) + params_.master_damping.cwiseProduct(v_s)).cwiseQuotient(alpha_p))
          : Eigen::Vector3d::Zero();
  out.f_A_M = params_.master_pd_stiffness.cwiseProduct(e_m) + params_.master_pd_damping.cwiseProduct(de_m) +
              z_m_of_v_s + alpha_f.cwiseProduct(f_tip);

  // Slave: F_sa = C_s(α_p·v_m − v_s) + α_p·Ẑ_s[v_m] + F_h/α_f  (channels C1 and C3).
  const Eigen::Vector3d e_s = out.slave.p_ST_reference - AsEigen(slave.p_ST);
  const Eigen::Vector3d de_s = out.slave.v_ST_reference - v_s;
  const Eigen::Vector3d z_s_of_v_m =
      alpha_p.cwiseProduct(params_.slave_mass.cwiseProduct(a_m) + params_.slave_damping.cwiseProduct(master.v_MH));
  // (kObserver: a_m = 0, so this is C1's α_p·b̂_s·v_m, and C3 = 1 + C5 = 0: with the slave removing the external
  // force, a hand-force channel would push it unopposed.)
  out.slave.f_S_feedforward = z_s_of_v_m;
  if (differentiate && master.has_handle_force) {
    const Eigen::Vector3d f_hand = filter_.Update(master.f_H_M, &state->hand_force_filter);
    out.slave.f_S_feedforward += f_hand.cwiseQuotient(alpha_f);
  } else if (differentiate) {
    out.status = Worse(out.status, ControllerStatus::kMissingHandleForce);
  }
  out.slave.f_S_actuator = params_.slave_pd_stiffness.cwiseProduct(e_s) + params_.slave_pd_damping.cwiseProduct(de_s) +
                           out.slave.f_S_feedforward;
  EndTick(params_.common, &out);
  return out;
}

// --- (d) virtual coupling ---------------------------------------------------------------------------------------------

VirtualCouplingController::VirtualCouplingController(const VirtualCouplingParams& params)
    : params_(Validated(params)), filter_(params.force_filter) {}

ControllerOutput VirtualCouplingController::Update(const MasterMeasurement& master, const SlaveFeedback& slave,
                                                   double dt, State* state) const noexcept {
  ControllerOutput out;
  if (!BeginTick(params_.common, master, slave, dt, &out)) return out;
  const Eigen::Vector3d& alpha_p = params_.common.scales.slave_meters_per_master_meter;
  const Eigen::Vector3d f_hat = filter_.Update(AsEigen(slave.f_T_S), &state->filter);
  const Eigen::Vector3d stretch = master.p_MH - SlaveAtMasterScale(params_.common, slave.p_ST);
  const Eigen::Vector3d stretch_rate = master.v_MH - AsEigen(slave.v_ST).cwiseQuotient(alpha_p);
  const Eigen::Vector3d coupling_force =
      params_.coupling_stiffness.cwiseProduct(stretch) + params_.coupling_damping.cwiseProduct(stretch_rate);
  const Eigen::Vector3d& alpha_f = params_.common.scales.master_newtons_per_tip_newton;
  out.f_A_M = -coupling_force + params_.feedforward_fraction * alpha_f.cwiseProduct(f_hat);
  // The coupling's reaction on the slave, at slave scale (the same spring–damper, forces divided by α_f).
  out.slave.f_S_actuator = coupling_force.cwiseQuotient(alpha_f);
  EndTick(params_.common, &out);
  return out;
}

// --- interface adapter and factory ------------------------------------------------------------------------------

namespace {

template <typename Law, ControllerKind kKind>
class ControllerWithState final : public BilateralController {
 public:
  template <typename Params>
  explicit ControllerWithState(const Params& params) : law_(params) {}
  ControllerOutput Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt) noexcept override {
    return law_.Update(master, slave, dt, &state_);
  }
  void Reset() noexcept override { state_ = typename Law::State{}; }
  ControllerKind kind() const noexcept override { return kKind; }

 private:
  const Law law_;
  typename Law::State state_{};
};

}  // namespace

std::unique_ptr<BilateralController> MakeBilateralController(const ControllerConfig& config) {
  switch (config.kind) {
    case ControllerKind::kForceReflecting:
      return std::make_unique<ControllerWithState<ForceReflectingServo, ControllerKind::kForceReflecting>>(
          config.force_reflecting);
    case ControllerKind::kPositionPosition:
      return std::make_unique<ControllerWithState<PositionPositionController, ControllerKind::kPositionPosition>>(
          config.position_position);
    case ControllerKind::kFourChannel:
      return std::make_unique<ControllerWithState<FourChannelController, ControllerKind::kFourChannel>>(
          config.four_channel);
    case ControllerKind::kVirtualCoupling:
      return std::make_unique<ControllerWithState<VirtualCouplingController, ControllerKind::kVirtualCoupling>>(
          config.virtual_coupling);
  }
  throw common::ValidationError("controller.kind must be a known ControllerKind");
}

std::unique_ptr<BilateralController> MakeBilateralController(std::string_view kind_name, ControllerConfig config) {
  config.kind = ParseControllerKind(kind_name);
  return MakeBilateralController(config);
}

}  // namespace nanoteleop::teleop
