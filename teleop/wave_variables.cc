#include "teleop/wave_variables.h"

#include <cmath>

#include "common/validation.h"

namespace nanoteleop::teleop {

void WaveVariableParams::ValidateOrThrow() const {
  scales.ValidateOrThrow();
  common::Validator("wave_variables").Positive("impedance", impedance, "N·s/m").Positive("period", period_s, "s");
}

MasterWaveOutput CalcMasterWave(const WaveVariableParams& params, const Eigen::Vector3d& v_MH,
                                const Eigen::Vector3d& w) noexcept {
  const double b = params.impedance;
  const double root = std::sqrt(2.0 * b);
  MasterWaveOutput out;
  out.f_A_M = root * w - b * v_MH;  // −F_m
  out.u = root * v_MH - w;
  return out;
}

Eigen::Vector3d FilterWave(const Eigen::Vector3d& w, const Eigen::Vector3d& w_previous) noexcept {
  return 0.5 * (w + w_previous);
}

SlaveWaveOutput CalcSlaveWave(const WaveVariableParams& params, const Eigen::Vector3d& u,
                              const Eigen::Vector3d& f_T_S) noexcept {
  const double b = params.impedance;
  const Eigen::Vector3d force = -params.scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S);  // F_s = α_f·F_e
  const Eigen::Vector3d velocity = (std::sqrt(2.0 * b) * u - force) / b;                       // ẋ_sd, master scale
  SlaveWaveOutput out;
  out.v_ST_command = params.scales.slave_meters_per_master_meter.cwiseProduct(velocity);
  out.w = u - std::sqrt(2.0 / b) * force;
  return out;
}

void LimitSlaveWave(const WaveVariableParams& params, const Eigen::Vector3d& u, const Eigen::Vector3d& f_T_S,
                    const Eigen::Vector3d& p_ST, SlaveWaveReservoir* reservoir, SlaveWaveOutput* out) noexcept {
  const Eigen::Vector3d force = -params.scales.master_newtons_per_tip_newton.cwiseProduct(f_T_S);  // F_s
  if (reservoir->started) {
    const Eigen::Vector3d displacement =
        (p_ST - reservoir->position_m).cwiseQuotient(params.scales.slave_meters_per_master_meter);
    reservoir->energy_J -= (0.5 * (reservoir->force_N + force)).cwiseProduct(displacement);
  }
  reservoir->force_N = force;
  reservoir->position_m = p_ST;
  reservoir->started = true;
  const double T = params.period_s;
  for (int i = 0; i < 3; ++i) {
    const double available = u[i] * u[i] + 2.0 * reservoir->energy_J[i] / T;  // the largest w² this tick
    if (available <= 0.0) {
      out->w[i] = 0.0;
    } else if (out->w[i] * out->w[i] > available) {
      out->w[i] = std::copysign(std::sqrt(available), out->w[i]);
    }
    reservoir->energy_J[i] += 0.5 * (u[i] * u[i] - out->w[i] * out->w[i]) * T;
  }
}

}  // namespace nanoteleop::teleop
