#include "teleop/analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nanoteleop::teleop {

namespace {

Complex Impedance(double mass, double damping, Complex s) { return mass * s + damping; }
Complex Pd(double stiffness, double damping, Complex s) { return damping + stiffness / s; }
Complex FirstOrderLag(double tau, Complex s) { return 1.0 / (tau * s + 1.0); }

/// s·(Z_s + C_s) = m_s·s² + (b_s + B_s)·s + K_s Hurwitz (K_s > 0 needed for a servo; m_s = 0 allowed).
bool SlaveLoopHurwitz(double m_s, double b_s, double k_s, double b_servo) {
  const double a1 = b_s + b_servo;
  if (m_s > 0.0) return a1 > 0.0 && k_s > 0.0;
  return m_s == 0.0 && a1 > 0.0 && k_s > 0.0;
}

PoleCondition FromBool(bool ok) { return ok ? PoleCondition::kVerifiedByStructure : PoleCondition::kViolated; }

}  // namespace

// --- architectures ----------------------------------------------------------------------------------------------

HybridParameters CalcForceReflectingH(const ForceReflectingModel& m, Complex s) {
  HybridParameters h;
  h.h11 = Impedance(m.master_mass, m.master_damping, s) + m.virtual_damping;
  h.h12 = m.alpha_f * FirstOrderLag(m.force_lag_s, s);
  if (m.ideal_position_slave) {
    h.h21 = -m.alpha_p * FirstOrderLag(m.position_lag_s, s);
    h.h22 = 0.0;
  } else {
    const Complex c_s = Pd(m.servo_stiffness, m.servo_damping, s);
    const Complex z_cs = Impedance(m.slave_mass, m.slave_damping, s) + c_s;
    h.h21 = -m.alpha_p * c_s / z_cs;
    h.h22 = 1.0 / z_cs;
  }
  return h;
}

HybridParameters CalcPositionPositionH(const PositionPositionModel& m, Complex s) {
  const Complex z_m = Impedance(m.master_mass, m.master_damping, s);
  const Complex z_s = Impedance(m.slave_mass, m.slave_damping, s);
  const Complex c_m = Pd(m.master_pd_stiffness, m.master_pd_damping, s);
  const Complex c_s = Pd(m.slave_pd_stiffness, m.slave_pd_damping, s);
  const Complex z_cs = z_s + c_s;
  return HybridParameters{z_m + c_m * z_s / z_cs, c_m / (m.alpha_p * z_cs), -m.alpha_p * c_s / z_cs, 1.0 / z_cs};
}

HybridParameters CalcFourChannelH(Complex z_m, Complex z_s, Complex c_m, Complex c_s, const FourChannelGains& g) {
  const Complex z_cm = z_m + c_m;
  const Complex z_cs = z_s + c_s;
  const Complex d = (1.0 + g.c6) * z_cs - g.c3 * g.c4;
  HybridParameters h;
  h.h11 = (z_cm * z_cs + g.c1 * g.c4) / d;
  h.h12 = (g.c2 * z_cs - (1.0 + g.c5) * g.c4) / d;
  h.h21 = -(g.c1 * (1.0 + g.c6) + g.c3 * z_cm) / d;
  h.h22 = ((1.0 + g.c5) * (1.0 + g.c6) - g.c2 * g.c3) / d;
  return h;
}

FourChannelGains CalcScaledTransparentGains(const FourChannelModel& m, Complex s) {
  const Complex z_m = Impedance(m.master_mass, m.master_damping, s);
  const Complex z_s = Impedance(m.slave_mass, m.slave_damping, s);
  const Complex c_m = Pd(m.master_pd_stiffness, m.master_pd_damping, s);
  const Complex c_s = Pd(m.slave_pd_stiffness, m.slave_pd_damping, s);
  return FourChannelGains{m.alpha_p * (z_s + c_s), m.alpha_f, 1.0 / m.alpha_f, -(z_m + c_m) / m.alpha_p, 0.0, 0.0};
}

FourChannelGains CalcRealisedFourChannelGains(const FourChannelModel& m, Complex s) {
  if (m.slave_force_observer_rad_s > 0.0) {
    const Complex c_m = Pd(m.master_pd_stiffness, m.master_pd_damping, s);
    const Complex c_s = Pd(m.slave_pd_stiffness, m.slave_pd_damping, s);
    const Complex h_f = FirstOrderLag(m.force_lag_s, s);
    const Complex q = m.slave_force_observer_rad_s / (s + m.slave_force_observer_rad_s);
    return FourChannelGains{m.alpha_p * (c_s + m.slave_damping), m.alpha_f * h_f, 0.0, -c_m / m.alpha_p, -q, 0.0};
  }
  const Complex differentiator =
      m.acceleration_filter_rad_s > 0.0 ? s / (s / m.acceleration_filter_rad_s + 1.0) : s;  // s·F_a(s)
  const double scale = 1.0 + m.mass_error;
  const Complex z_m_hat = scale * m.master_mass * differentiator + m.master_damping;
  const Complex z_s_hat = scale * m.slave_mass * differentiator + m.slave_damping;
  const Complex c_m = Pd(m.master_pd_stiffness, m.master_pd_damping, s);
  const Complex c_s = Pd(m.slave_pd_stiffness, m.slave_pd_damping, s);
  const Complex h_f = FirstOrderLag(m.force_lag_s, s);
  return FourChannelGains{m.alpha_p * (c_s + z_s_hat), m.alpha_f * h_f, h_f / m.alpha_f, -(c_m + z_m_hat) / m.alpha_p,
                          0.0, 0.0};
}

HybridParameters CalcFourChannelH(const FourChannelModel& m, Complex s) {
  return CalcFourChannelH(Impedance(m.master_mass, m.master_damping, s), Impedance(m.slave_mass, m.slave_damping, s),
                          Pd(m.master_pd_stiffness, m.master_pd_damping, s),
                          Pd(m.slave_pd_stiffness, m.slave_pd_damping, s), CalcRealisedFourChannelGains(m, s));
}

HybridParameters CalcVirtualCouplingH(const VirtualCouplingModel& m, Complex s) {
  const Complex z_m = Impedance(m.master_mass, m.master_damping, s);
  const Complex z_s = Impedance(m.slave_mass, m.slave_damping, s);
  const Complex c_vc = Pd(m.coupling_stiffness, m.coupling_damping, s);
  const Complex c_s = Pd(m.servo_stiffness, m.servo_damping, s);
  const Complex z_cs = z_s + c_s;
  return HybridParameters{z_m + c_vc * z_s / z_cs,
                          m.feedforward_fraction * m.alpha_f * FirstOrderLag(m.force_lag_s, s) + c_vc / (m.alpha_p * z_cs),
                          -m.alpha_p * c_s / z_cs, 1.0 / z_cs};
}

HybridFunction AsHybridFunction(const ForceReflectingModel& model) {
  return [model](Complex s) { return CalcForceReflectingH(model, s); };
}
HybridFunction AsHybridFunction(const PositionPositionModel& model) {
  return [model](Complex s) { return CalcPositionPositionH(model, s); };
}
HybridFunction AsHybridFunction(const FourChannelModel& model) {
  return [model](Complex s) { return CalcFourChannelH(model, s); };
}
HybridFunction AsHybridFunction(const VirtualCouplingModel& model) {
  return [model](Complex s) { return CalcVirtualCouplingH(model, s); };
}

PoleCondition CalcPoleCondition(const ForceReflectingModel& m) {
  // h11 is a polynomial; h22 = 0 (ideal slave) or 1/(Z_s + C_s). Filter poles −1/τ are stable for τ ≥ 0.
  if (m.force_lag_s < 0.0 || m.position_lag_s < 0.0) return PoleCondition::kViolated;
  if (m.ideal_position_slave) return PoleCondition::kVerifiedByStructure;
  return FromBool(SlaveLoopHurwitz(m.slave_mass, m.slave_damping, m.servo_stiffness, m.servo_damping));
}
PoleCondition CalcPoleCondition(const PositionPositionModel& m) {
  return FromBool(SlaveLoopHurwitz(m.slave_mass, m.slave_damping, m.slave_pd_stiffness, m.slave_pd_damping));
}
PoleCondition CalcPoleCondition(const FourChannelModel& m) {
  const bool exact = m.mass_error == 0.0 && m.acceleration_filter_rad_s == 0.0 && m.force_lag_s == 0.0 &&
                     m.slave_force_observer_rad_s == 0.0;
  return exact ? PoleCondition::kVerifiedByStructure : PoleCondition::kAssumed;  // exact: h11 = h22 ≡ 0
}
PoleCondition CalcPoleCondition(const VirtualCouplingModel& m) {
  if (m.force_lag_s < 0.0) return PoleCondition::kViolated;
  return FromBool(SlaveLoopHurwitz(m.slave_mass, m.slave_damping, m.servo_stiffness, m.servo_damping));
}

double CalcSlaveServoBandwidth(double m_s, double b_s, double k_s, double b_servo) {
  const auto magnitude = [&](double omega) {
    const Complex s(0.0, omega);
    const Complex c_s = Pd(k_s, b_servo, s);
    return std::abs(c_s / (Impedance(m_s, b_s, s) + c_s));
  };
  const double threshold = 1.0 / std::sqrt(2.0);
  double lo = 1e-3;
  if (magnitude(lo) < threshold) return lo;
  for (double hi = lo * 1.1; hi <= 1e9; lo = hi, hi *= 1.1) {
    if (magnitude(hi) < threshold) {
      while ((hi - lo) > 1e-10 * hi) {
        const double mid = 0.5 * (lo + hi);
        (magnitude(mid) < threshold ? hi : lo) = mid;
      }
      return hi;
    }
  }
  return std::numeric_limits<double>::infinity();
}

// --- stability bounds -------------------------------------------------------------------------------------------

double CalcColgateSchenkelMaxStiffness(double device_damping, double sample_period_s, double virtual_damping) {
  return 2.0 * (device_damping - std::abs(virtual_damping)) / sample_period_s;
}

double CalcAbbottOkamuraMaxStiffness(double device_damping, double sample_period_s, double coulomb_friction_N,
                                     double quantization_m) {
  return std::min(2.0 * device_damping / sample_period_s, 2.0 * coulomb_friction_N / quantization_m);
}

StiffnessInterval CalcCoupledStabilityInterval(double m, double b, double k_h, double tau) {
  return StiffnessInterval{-k_h, b / tau + b * b / m + k_h * b * tau / m};
}

bool IsHurwitzCubic(double a3, double a2, double a1, double a0) {
  return a3 > 0.0 && a2 > 0.0 && a1 > 0.0 && a0 > 0.0 && a2 * a1 > a3 * a0;
}

// --- Z-width ------------------------------------------------------------------------------------------------------

double CalcZWidthMaxStiffness(const ZWidthParams& p) {
  switch (p.mode) {
    case MasterControlMode::kOpenLoopImpedance:
      return std::max(0.0, CalcColgateSchenkelMaxStiffness(p.device_damping, p.sample_period_s, p.wall_damping));
    case MasterControlMode::kClosedLoopImpedance:
      return std::max(0.0, CalcColgateSchenkelMaxStiffness(p.device_damping / (1.0 + p.force_gain), p.sample_period_s,
                                                           p.wall_damping));
    case MasterControlMode::kClosedLoopAdmittance:
      return std::min(p.inner_stiffness,
                      std::max(0.0, CalcColgateSchenkelMaxStiffness(p.device_damping, p.sample_period_s,
                                                                    p.inner_damping)));
  }
  return 0.0;
}

Complex CalcZMin(const ZWidthParams& p, double omega) {
  const Complex s(0.0, omega);
  const Complex z_d = Impedance(p.device_mass, p.device_damping, s);
  switch (p.mode) {
    case MasterControlMode::kOpenLoopImpedance:
      return z_d;
    case MasterControlMode::kClosedLoopImpedance:
      return z_d / (1.0 + p.force_gain);
    case MasterControlMode::kClosedLoopAdmittance: {
      const Complex z_v = Impedance(p.virtual_mass, p.virtual_damping, s);
      const Complex c_p = Pd(p.inner_stiffness, p.inner_damping, s);
      return z_v * (z_d + c_p) / (z_v + c_p);
    }
  }
  return z_d;
}

Complex CalcZMax(const ZWidthParams& p, double omega) {
  const Complex s(0.0, omega);
  const double k_max = CalcZWidthMaxStiffness(p);
  switch (p.mode) {
    case MasterControlMode::kOpenLoopImpedance:
    case MasterControlMode::kClosedLoopImpedance:
      return CalcZMin(p, omega) + p.wall_damping + k_max / s;
    case MasterControlMode::kClosedLoopAdmittance:
      return Impedance(p.device_mass, p.device_damping, s) + p.inner_damping + k_max / s;
  }
  return 0.0;
}

std::vector<ZWidthPoint> CalcZWidth(const ZWidthParams& params, const std::vector<double>& omegas) {
  std::vector<ZWidthPoint> points;
  points.reserve(omegas.size());
  for (const double omega : omegas) {
    ZWidthPoint point;
    point.omega = omega;
    point.z_min = CalcZMin(params, omega);
    point.z_max = CalcZMax(params, omega);
    point.ratio = std::abs(point.z_max) / std::abs(point.z_min);
    points.push_back(point);
  }
  return points;
}

}  // namespace nanoteleop::teleop
