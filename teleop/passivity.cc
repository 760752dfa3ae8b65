#include "teleop/passivity.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::teleop {

namespace {

constexpr common::NameTable<PassivityMethod, 4> kPassivityMethodNames = {{
    {PassivityMethod::kObserver, "observer"},
    {PassivityMethod::kOnePort, "one_port"},
    {PassivityMethod::kTwoPort, "two_port"},
    {PassivityMethod::kWaveVariables, "wave_variables"},
}};

}  // namespace

std::string_view PassivityMethodName(PassivityMethod method) noexcept {
  return common::NameOf(kPassivityMethodNames, method);
}

PassivityMethod ParsePassivityMethod(std::string_view name) {
  return common::ParseName(kPassivityMethodNames, "passivity.method", name);
}

void PassivityParams::ValidateOrThrow() const {
  scales.ValidateOrThrow();
  const common::Validator v("passivity");
  v.Positive("sample_period_s", sample_period_s, "s");
  v.Positive("min_velocity", min_velocity, "m/s");
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) v.Positive(std::string("max_damping.") + kAxes[i], max_damping[i], "N·s/m");
}

ScaledPassivityController::ScaledPassivityController(const PassivityParams& params)
    : params_((params.ValidateOrThrow(), params)), power_scale_(params.scales.PowerScale()) {}

PassivityOutput ScaledPassivityController::Update(const Eigen::Vector3d& f_A_M, const Eigen::Vector3d& v_MH,
                                                  const Eigen::Vector3d& f_T_S, const Eigen::Vector3d& v_ST,
                                                  PassivityState* state) const noexcept {
  PassivityOutput out;
  out.f_A_M = f_A_M;
  if (!f_A_M.allFinite() || !v_MH.allFinite() || !f_T_S.allFinite() || !v_ST.allFinite()) {
    out.status = PassivityStatus::kInvalidInput;
    return out;
  }
  const double dt = params_.sample_period_s;
  int worst = 0;  // 0 passive, 1 dissipating, 2 saturated
  for (int i = 0; i < 3; ++i) {
    // Master-port power −f_A·v_m minus scaled environment-port power (α_f/α_p)·F_e·v_s with F_e = −f_T_S.
    const double power = -f_A_M[i] * v_MH[i] + power_scale_[i] * f_T_S[i] * v_ST[i];
    double energy = state->energy_J[i] + dt * power;
    double alpha = 0.0;
    if (energy < 0.0) {
      const double v = v_MH[i];
      if (params_.controller_enabled && std::abs(v) > params_.min_velocity) {
        const double needed = -energy / (dt * v * v);
        alpha = std::min(needed, params_.max_damping[i]);
        const double dissipated = dt * alpha * v * v;
        energy += dissipated;
        state->dissipated_J[i] += dissipated;
        out.f_A_M[i] -= alpha * v;
        worst = std::max(worst, alpha < needed ? 2 : 1);
      } else {
        worst = 2;
      }
    }
    state->energy_J[i] = energy;
    state->damping[i] = alpha;
    state->min_energy_J[i] = std::min(state->min_energy_J[i], energy);
  }
  out.status = worst == 0 ? PassivityStatus::kPassive
                          : (worst == 1 ? PassivityStatus::kDissipating : PassivityStatus::kSaturated);
  return out;
}

}  // namespace nanoteleop::teleop
