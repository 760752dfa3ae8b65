#pragma once
/// `cantilever-thermal`: spring constant and resonance of an AFM cantilever from its thermal noise
/// [docs/models.md §7; Hutter & Bechhoefer, RSI 64, 1868 (1993); Butt & Jaschke, Nanotechnology 6, 1 (1995);
/// Sader, Chon & Mulvaney, RSI 70, 3967 (1999); Sader, J. Appl. Phys. 84, 64 (1998)].
///
/// 1. Spectrum: one-sided PSD by Welch's method [Welch, IEEE Trans. Audio Electroacoust. 15, 70 (1967)]: Hann
///    window w_n = sin²(πn/N) (periodic form), 50 % overlap, segment mean removed, |FFT|²·2/(fs·Σw²) (the DC and
///    Nyquist bins not doubled), averaged over K segments. Radix-2 FFT written here (N a power of two).
///    Units: input m (or any unit u), PSD u²/Hz, frequencies Hz.
/// 2. Model (white background + simple harmonic oscillator):
///        S(f) = A_w + P·f0⁴/((f0² − f²)² + (f·f0/Q)²)
///    A_w (u²/Hz) white (detector) floor, P (u²/Hz) the SHO's zero-frequency level, f0 (Hz), Q.
///    The SHO part integrates to ⟨z²⟩ = ∫0^∞ … df = (π/2)·P·Q·f0.
/// 3. Fit in log space: residual r_k = ln Ŝ_k − b − ln S(f_k), b = ψ(K_e) − ln K_e the mean of ln(χ²_{2K_e}/2K_e)
///    (ψ = digamma, K_e the effective number of independent averages, see WelchSpectrum), so the log-periodogram's
///    constant bias does not leak into P and A_w. Constant weights in log space are the right weighting for a
///    periodogram (its standard deviation is proportional to its mean). The per-bin variance is estimated from
///    the residuals (reduced χ²), and the covariance is the sandwich (JᵀJ)⁻¹JᵀΡJ(JᵀJ)⁻¹·s² with the bin
///    correlation Ρ of the Hann window (adjacent bins 0.444, next 0.028, computed from the window), because
///    Welch bins are not independent; without it the stderr would be ~30 % low.
/// 4. Spring constant by equipartition: k = χ·k_B·T/⟨z²⟩ with the fitted SHO area (the white floor excluded):
///    χ = 0.817 for an optical-lever (OBD) signal calibrated statically (default), 0.971 for a true first-mode
///    end displacement, 1 for a point-mass oscillator (actuators/cantilever_beam.h constants, docs/models.md §7).
///    Derived "spring_constant" (N/m) carries a propagated stderr from the (P, Q, f0) covariance.
/// 5. Optional Sader method (rectangular beam in a fluid): k = 0.1906·ρ_f·b²·L·Q·Γ_i(Re)·ω_f², ω_f = 2πf0,
///    Re = ρ_f·ω_f·b²/(4η), Γ_i the imaginary part of Γ(Re) = Ω(Re)·Γ_circ(Re):
///        Γ_circ(Re) = 1 + 4i·K1(−i√(iRe))/(√(iRe)·K0(−i√(iRe)))   (Sader 1998 eq. 18; K_n modified Bessel)
///        Ω(Re) = Ω_r + iΩ_i, rational functions of τ = log10 Re (Sader 1998 eq. 21; valid 1e-6 <= Re <= 1e4)
///    Ω's coefficients were cross-checked against an independent public implementation of Sader's formulas (same
///    digits). K0 and K1 of the complex argument are computed here: ascending series for |z| < 9, the Hankel
///    asymptotic series beyond (both accurate to < 1e-7 relative there; the tests check the real-argument values
///    against std::cyl_bessel_k and the derivative identity K0' = −K1 for complex z).
/// Validity: first mode well separated from the others; Q > 0.5 (the model itself holds for any Q > 0, but the
///    automatic initial guess needs a visible peak); bin width ≪ f0/Q (the Hann window's spectral smoothing
///    biases Q low by ~(0.58·Δf/(f0/2Q))²; the fit reports the ratio as "bins_per_linewidth" — keep it >= 10).

#include <complex>
#include <span>
#include <vector>

#include "actuators/cantilever_beam.h"
#include "common/physical_constants.h"
#include "identification/fit_options.h"
#include "identification/fit_result.h"

namespace nanoteleop::identification {

struct WelchSpectrum {
  std::vector<double> frequency;  ///< Hz, bins 0 … N/2.
  std::vector<double> psd;        ///< one-sided, u²/Hz.
  int segments = 0;               ///< K.
  /// K_e = K/(1 + 2ρ·(K − 1)/K), ρ = (Σ w_n w_{n+N/2})²/(Σ w²)² the periodogram correlation of overlapping
  /// segments, Σ over the N/2 overlapping samples ((1/6)² for Hann at 50 %) [Welch 1967].
  double effective_segments = 0.0;
  double bin_width = 0.0;               ///< Δf = fs/N, Hz.
  std::vector<double> bin_correlation;  ///< ρ_m of bins m apart (m = 0, 1, 2, …; ρ_0 = 1), Hann.
};

/// Welch PSD of `signal` (uniform sampling interval `dt`, s) with Hann segments of `segment_length` (a power of
/// two >= 16) and 50 % overlap. Throws common::ValidationError for non-finite samples, bad dt or a signal
/// shorter than one segment.
WelchSpectrum CalcWelchPsd(std::span<const double> signal, double dt, int segment_length);

/// In-place radix-2 FFT (forward, e^{−2πikn/N}); size must be a power of two.
void CalcFft(std::vector<std::complex<double>>& data);

/// Digamma ψ(x) and trigamma ψ'(x) for x > 0 (recurrence to x >= 10, then the asymptotic series; |error| < 1e-13).
double CalcDigamma(double x);
double CalcTrigamma(double x);

struct SaderOptions {
  bool enabled = false;
  double fluid_density = 1.18;        ///< ρ_f, kg/m³ (air at 25 °C; water 997).
  double fluid_viscosity = 1.86e-5;   ///< η, Pa·s (air at 25 °C; water 8.9e-4).
  double width = 50e-6;               ///< b, m.
  double length = 450e-6;             ///< L, m.
};

struct ThermalFitOptions {
  double temperature = common::kRoomTemperature;  ///< T, K.
  double equipartition_factor = actuators::kObdFirstModeEquipartitionFactor;  ///< χ (see the file comment).
  int segment_length = 8192;     ///< Welch segment N (power of two).
  double min_frequency = 0.0;    ///< Fit band, Hz; 0 → 4·Δf.
  double max_frequency = 0.0;    ///< Fit band, Hz; 0 → 0.8·Nyquist.
  ParameterSetting resonance_frequency{};  ///< f0, Hz (initial: the PSD maximum in the band).
  ParameterSetting quality_factor{};       ///< Q (initial: f0/FWHM).
  ParameterSetting sho_level{};            ///< P, u²/Hz.
  ParameterSetting white_level{};          ///< A_w, u²/Hz (bound >= 0). Fixed(0) when there is no floor.
  LossOptions loss{};                      ///< On the log residuals (dimensionless).
  SaderOptions sader{};
  SolverSettings solver{};

  void ValidateOrThrow() const;
};

/// Fits the SHO + white model to a given Welch spectrum. Parameters: resonance_frequency (Hz), quality_factor
/// (1), sho_level (u²/Hz), white_level (u²/Hz); derived: mean_square_deflection (u²), spring_constant (N/m, for
/// u = m), sader_spring_constant (N/m, when enabled), bins_per_linewidth. Residuals are the log residuals.
FitResult FitThermalSpectrum(const WelchSpectrum& spectrum, const ThermalFitOptions& options);

/// Welch spectrum of the deflection time series (m, interval dt in s), then FitThermalSpectrum.
FitResult FitCantileverThermal(std::span<const double> deflection_m, double dt, const ThermalFitOptions& options);

// ----- Sader hydrodynamics ---------------------------------------------------------------------------------------

/// Modified Bessel functions K0(z), K1(z) for complex z with Re z > 0 (file comment for the method).
std::complex<double> CalcBesselK0(std::complex<double> z);
std::complex<double> CalcBesselK1(std::complex<double> z);
/// Γ_circ(Re), the hydrodynamic function of a circular cylinder (Re > 0).
std::complex<double> CalcCircularHydrodynamicFunction(double reynolds);
/// Ω(Re), Sader's rectangular correction (1e-6 <= Re <= 1e4).
std::complex<double> CalcRectangularCorrection(double reynolds);
/// Γ_rect(Re) = Ω·Γ_circ.
std::complex<double> CalcRectangularHydrodynamicFunction(double reynolds);
/// Re = ρ_f·ω·b²/(4η).
double CalcSaderReynoldsNumber(double fluid_density, double fluid_viscosity, double width, double angular_frequency);
/// k = 0.1906·ρ_f·b²·L·Q·Γ_i(Re)·ω_f², N/m. Throws common::ValidationError outside the validity range of Ω.
double CalcSaderSpringConstant(const SaderOptions& sader, double resonance_frequency, double quality_factor);

}  // namespace nanoteleop::identification
