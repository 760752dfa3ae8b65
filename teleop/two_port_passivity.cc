#include "teleop/two_port_passivity.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/validation.h"

namespace nanoteleop::teleop {

namespace {

// The worst status over the axes: 0 passive, 1 dissipating, 2 saturated.
PassivityStatus StatusOf(int worst) noexcept {
  return worst == 0 ? PassivityStatus::kPassive
                    : (worst == 1 ? PassivityStatus::kDissipating : PassivityStatus::kSaturated);
}

// Books the port power out of the network on `axis` for one tick (≤ 0: input) and returns the deficit
// W = E_out − E_in,peer (≤ 0: none).
double BookPower(double power_out, double dt, int axis, TwoPortState* state) noexcept {
  if (power_out <= 0.0) {
    state->input_J[axis] -= dt * power_out;
    return 0.0;
  }
  state->output_J[axis] += dt * power_out;
  return state->output_J[axis] - state->peer_input_J[axis];
}

// Damping against the deficit W > 0 at the port velocity v (master scale): β = W/(ΔT·v²) ≤ limit if |v| > v_min,
// its dissipation ΔT·β·v² booked. Returns β; *worst becomes at least 1 (dissipating) or 2 (saturated).
double DampDeficit(double deficit, double v, double limit, double v_min, double dt, int axis, TwoPortState* state,
                   int* worst) noexcept {
  if (std::abs(v) <= v_min) {
    *worst = 2;
    return 0.0;
  }
  const double needed = deficit / (dt * v * v);
  const double beta = std::min(needed, limit);
  const double dissipated = dt * beta * v * v;
  state->output_J[axis] -= dissipated;
  state->dissipated_J[axis] += dissipated;
  *worst = std::max(*worst, beta < needed ? 2 : 1);
  return beta;
}

}  // namespace

void TwoPortPassivityParams::ValidateOrThrow() const {
  scales.ValidateOrThrow();
  const common::Validator v("two_port_passivity");
  v.Positive("sample_period_s", sample_period_s, "s");
  v.Positive("min_velocity", min_velocity, "m/s");
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) v.Positive(std::string("max_damping.") + kAxes[i], max_damping[i], "N·s/m");
}

bool TakePeerEnergy(std::uint64_t sequence, const Eigen::Vector3d& peer_input_J, TwoPortState* state) noexcept {
  if (!peer_input_J.allFinite()) return false;
  if (state->peer_taken && sequence <= state->peer_sequence) return false;
  state->peer_taken = true;
  state->peer_sequence = sequence;
  state->peer_input_J = peer_input_J;
  return true;
}

TwoPortPassivityController::TwoPortPassivityController(const TwoPortPassivityParams& params)
    : params_((params.ValidateOrThrow(), params)) {}

TwoPortMasterOutput TwoPortPassivityController::UpdateMaster(const Eigen::Vector3d& f_A_M, const Eigen::Vector3d& v_MH,
                                                             TwoPortState* state) const noexcept {
  TwoPortMasterOutput out;
  out.f_A_M = f_A_M;
  if (!f_A_M.allFinite() || !v_MH.allFinite()) {
    out.status = PassivityStatus::kInvalidInput;
    return out;
  }
  const double dt = params_.sample_period_s;
  int worst = 0;
  for (int i = 0; i < 3; ++i) {
    const double v = v_MH[i];
    // Out of the network: −P_M = −F_1·v_m = f_A_M·v_m.
    const double deficit = BookPower(f_A_M[i] * v, dt, i, state);
    double alpha = 0.0;
    if (deficit > 0.0) {
      alpha = DampDeficit(deficit, v, params_.max_damping[i], params_.min_velocity, dt, i, state, &worst);
      out.f_A_M[i] -= alpha * v;
    }
    state->correction[i] = alpha;
  }
  out.status = StatusOf(worst);
  return out;
}

TwoPortSlaveMotionOutput TwoPortPassivityController::UpdateSlaveMotion(const Eigen::Vector3d& v_ST_command,
                                                                       const Eigen::Vector3d& f_T_S,
                                                                       TwoPortState* state) const noexcept {
  TwoPortSlaveMotionOutput out;
  out.v_ST = v_ST_command;
  if (!v_ST_command.allFinite() || !f_T_S.allFinite()) {
    out.status = PassivityStatus::kInvalidInput;
    return out;
  }
  const scaling::ScaleFactors& scales = params_.scales;
  const double dt = params_.sample_period_s;
  int worst = 0;
  for (int i = 0; i < 3; ++i) {
    const double alpha_p = scales.slave_meters_per_master_meter[i];
    const double force = -scales.master_newtons_per_tip_newton[i] * f_T_S[i];  // α_f·F_e
    const double v = v_ST_command[i] / alpha_p;
    const double deficit = BookPower(force * v, dt, i, state);  // P_S out of the network
    double beta = 0.0;
    if (deficit > 0.0) {
      const double needed = deficit / (dt * force * force);
      beta = std::min(needed, v / force);  // v/F > 0 here: at most v' = 0
      const double dissipated = dt * beta * force * force;
      state->output_J[i] -= dissipated;
      state->dissipated_J[i] += dissipated;
      out.v_ST[i] = alpha_p * (v - beta * force);
      worst = std::max(worst, beta < needed ? 2 : 1);
    }
    state->correction[i] = beta;
  }
  out.status = StatusOf(worst);
  return out;
}

TwoPortSlaveForceOutput TwoPortPassivityController::UpdateSlaveForce(const Eigen::Vector3d& v_ST,
                                                                     const Eigen::Vector3d& f_T_S,
                                                                     const Eigen::Vector3d& max_slave_damping,
                                                                     TwoPortState* state) const noexcept {
  TwoPortSlaveForceOutput out;
  if (!v_ST.allFinite() || !f_T_S.allFinite() || !max_slave_damping.allFinite()) {
    out.status = PassivityStatus::kInvalidInput;
    return out;
  }
  const scaling::ScaleFactors& scales = params_.scales;
  const Eigen::Vector3d impedance_scale = scales.ImpedanceScale();  // α_f·α_p
  const double dt = params_.sample_period_s;
  int worst = 0;
  for (int i = 0; i < 3; ++i) {
    const double force = -scales.master_newtons_per_tip_newton[i] * f_T_S[i];
    const double v = v_ST[i] / scales.slave_meters_per_master_meter[i];
    const double deficit = BookPower(force * v, dt, i, state);
    double beta = 0.0;
    if (deficit > 0.0) {
      const double limit = std::min(params_.max_damping[i], max_slave_damping[i] * impedance_scale[i]);
      beta = DampDeficit(deficit, v, limit, params_.min_velocity, dt, i, state, &worst);
      out.f_damping_S[i] = -beta / impedance_scale[i] * v_ST[i];
    }
    state->correction[i] = beta;
  }
  out.status = StatusOf(worst);
  return out;
}

}  // namespace nanoteleop::teleop
