#include "teleop/master_control.h"

#include <string>

#include "common/enum_names.h"
#include "common/error.h"
#include "common/validation.h"

namespace nanoteleop::teleop {
namespace {

constexpr common::NameTable<MasterControlMode, 3> kModeNames = {{
    {MasterControlMode::kOpenLoopImpedance, "open_loop_impedance"},
    {MasterControlMode::kClosedLoopImpedance, "closed_loop_impedance"},
    {MasterControlMode::kClosedLoopAdmittance, "closed_loop_admittance"},
}};

}  // namespace

void MasterControlParams::ValidateOrThrow() const {
  const common::Validator v("master_control");
  v.Positive("sample_period_s", sample_period_s, "s");
  v.NonNegative("force_gain", force_gain, "");
  v.Positive("virtual_mass", virtual_mass, "kg");
  v.NonNegative("virtual_damping", virtual_damping, "N·s/m");
  v.NonNegative("inner_stiffness", inner_stiffness, "N/m");
  v.NonNegative("inner_damping", inner_damping, "N·s/m");
}

MasterControlLaw::MasterControlLaw(const MasterControlParams& params) : params_((params.ValidateOrThrow(), params)) {}

MasterControlOutput MasterControlLaw::Update(const MasterControlInput& in, MasterControlState* state) const noexcept {
  MasterControlOutput out;
  if (!in.p_MH.allFinite() || !in.v_MH.allFinite() || !in.f_display_M.allFinite() ||
      (in.has_handle_force && !in.f_H_M.allFinite())) {
    out.status = MasterControlStatus::kInvalidInput;
    return out;  // f_A = 0
  }
  switch (params_.mode) {
    case MasterControlMode::kOpenLoopImpedance:
      out.f_A_M = in.f_display_M;
      break;
    case MasterControlMode::kClosedLoopImpedance:
      if (in.has_handle_force) {
        out.f_A_M = in.f_display_M + params_.force_gain * (in.f_display_M + in.f_H_M);
      } else {
        out.f_A_M = in.f_display_M;
        out.status = MasterControlStatus::kMissingHandleForce;
      }
      break;
    case MasterControlMode::kClosedLoopAdmittance: {
      if (!state->initialised) {
        state->p_desired = in.p_MH;
        state->v_desired.setZero();
        state->initialised = true;
      }
      const double t = params_.sample_period_s;
      if (in.has_handle_force) {
        state->v_desired = (params_.virtual_mass * state->v_desired + t * (in.f_H_M + in.f_display_M)) /
                           (params_.virtual_mass + t * params_.virtual_damping);
        state->p_desired += t * state->v_desired;
      } else {
        state->v_desired.setZero();
        out.status = MasterControlStatus::kMissingHandleForce;
      }
      out.f_A_M = params_.inner_stiffness * (state->p_desired - in.p_MH) +
                  params_.inner_damping * (state->v_desired - in.v_MH);
      break;
    }
  }
  return out;
}

std::string_view MasterControlModeName(MasterControlMode mode) noexcept {
  return common::NameOf(kModeNames, mode);
}

MasterControlMode ParseMasterControlMode(std::string_view name) {
  return common::ParseName(kModeNames, "master_control.mode", name);
}

}  // namespace nanoteleop::teleop
