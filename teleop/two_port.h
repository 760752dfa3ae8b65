#pragma once
/// Linear two-port tools for teleoperator analysis (docs/models.md §9.3, §9.4, §10.3). Offline (not per tick): these
/// may allocate.
///
/// Hybrid convention: [F_h; −v_s] = H(s)·[v_m; F_e], with v_s positive into the environment and F_e = Z_e·v_s the
/// force the slave exerts on the environment (F_e = −f_T_S in the AFM convention). s = jω, ω in rad/s.
///   Transmitted impedance  Z_t = (h11 + (h11·h22 − h12·h21)·Z_e)/(1 + h22·Z_e).
///   Scaled ideal           H = [[0, α_f], [−α_p, 0]]  →  Z_t = α_f·α_p·Z_e  (V15).
///   Transparency error     max over the grid and the environments of |Z_t/(α_f·α_p·Z_e) − 1|.
///   Llewellyn (absolute stability for every passive operator and environment):
///     (i) h11, h22 have no RHP poles (imaginary-axis poles simple with positive real residues);
///    (ii) Re h11 ≥ 0, Re h22 ≥ 0;
///   (iii) η(ω) = (2·Re h11·Re h22 − Re(h12·h21))/|h12·h21| ≥ 1 (Llewellyn's η; for h12·h21 = 0, (iii) holds).
///   Condition (i) cannot be decided from samples on the jω axis; the caller states how it is known
///   (`PoleCondition`), from the architecture's structure (analysis.h) or as an assumption. The margin returned is
///   min over ω of η − 1 (0 for the ideal teleoperator: "marginal, with equality").

#include <complex>
#include <functional>
#include <vector>

namespace nanoteleop::teleop {

using Complex = std::complex<double>;

struct HybridParameters {
  Complex h11{};  ///< F_h/v_m at F_e = 0: free-motion impedance, N·s/m
  Complex h12{};  ///< F_h/F_e at v_m = 0: force scale (α_f ideally), N/N
  Complex h21{};  ///< −v_s/v_m at F_e = 0: minus the motion scale (−α_p ideally), m/m
  Complex h22{};  ///< −v_s/F_e at v_m = 0: slave admittance, m/(N·s)
};

/// H as a function of s = jω.
using HybridFunction = std::function<HybridParameters(Complex s)>;
/// Z_e as a function of s (e.g. k_e/s + b_e), N·s/m at the tip scale.
using ImpedanceFunction = std::function<Complex(Complex s)>;

HybridParameters IdealScaledTeleoperator(double alpha_p, double alpha_f);

Complex TransmittedImpedance(const HybridParameters& h, Complex z_e);

/// n ≥ 2 points log-spaced in [omega_min, omega_max], rad/s.
std::vector<double> LogFrequencyGrid(double omega_min, double omega_max, int n);

struct TransparencyResult {
  double max_error = 0.0;       ///< max |Z_t/(α_f·α_p·Z_e) − 1|
  double omega_at_max = 0.0;    ///< rad/s
  int environment_at_max = -1;  ///< index into the environment list
};

TransparencyResult CalcTransparencyError(const HybridFunction& h, const std::vector<ImpedanceFunction>& environments,
                                         double alpha_p, double alpha_f, const std::vector<double>& omegas);

enum class PoleCondition {
  kVerifiedByStructure,  ///< h11 and h22 denominators checked Hurwitz from the architecture's known structure
  kAssumed,              ///< not checked: the verdict is conditional on (i)
  kViolated,             ///< known RHP pole: not absolutely stable
};

enum class LlewellynVerdict {
  kAbsolutelyStable,     ///< (i)–(iii) with strict margin
  kMarginal,             ///< (i)–(iii) hold, min η − 1 within tolerance of 0
  kNotAbsolutelyStable,  ///< a condition fails somewhere on the grid
};

struct LlewellynResult {
  LlewellynVerdict verdict = LlewellynVerdict::kNotAbsolutelyStable;
  PoleCondition pole_condition = PoleCondition::kAssumed;
  double min_margin = 0.0;        ///< min over ω of η − 1 (+inf when h12·h21 ≡ 0)
  double omega_at_min = 0.0;      ///< rad/s
  double min_re_h11 = 0.0;        ///< N·s/m
  double min_re_h22 = 0.0;        ///< m/(N·s)
};

/// `tolerance`: relative tolerance of the sign tests (Re h ≥ −tol·|h|, η − 1 ≥ −tol); the default covers the
/// round-off of evaluating rational functions in double (a few ulps × condition).
LlewellynResult CheckLlewellyn(const HybridFunction& h, const std::vector<double>& omegas, PoleCondition poles,
                               double tolerance = 1e-9);

}  // namespace nanoteleop::teleop
