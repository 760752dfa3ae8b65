#pragma once
// A seeded thermal-noise deflection log for the cantilever-thermal tests (tests/identification, tests/apps): a simple harmonic
// oscillator (f0 = 20 kHz, Q = 50, k = 0.1 N/m, 298.15 K) driven by white thermal force, Euler–Maruyama with 20
// substeps per sample at 200 kHz; one column `d_nm` (deflection in nm).
#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "common/physical_constants.h"

namespace nanoteleop::testing {

struct ThermalLogSpec {
  double sample_rate_Hz = 200e3;
  double resonance_Hz = 20e3;
  double quality_factor = 50.0;
  double stiffness_N_per_m = 0.1;
  double temperature_K = 298.15;
};

/// Writes `samples` rows to `path`.
inline void WriteThermalDeflectionLog(const std::string& path, int samples, unsigned seed,
                                      const ThermalLogSpec& spec = {}) {
  const double w0 = 2.0 * common::kPi * spec.resonance_Hz, gamma = w0 / spec.quality_factor;
  const double mass = spec.stiffness_N_per_m / (w0 * w0), kbt = common::kBoltzmann * spec.temperature_K;
  const int substeps = 20;
  const double h = 1.0 / spec.sample_rate_Hz / substeps, drive = std::sqrt(2.0 * gamma * kbt / mass * h);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::ofstream out(path);
  out << "d_nm\n";
  double x = 0.0, v = 0.0;
  for (int i = 0; i < samples; ++i) {
    for (int j = 0; j < substeps; ++j) {
      v += (-w0 * w0 * x - gamma * v) * h + drive * gauss(rng);
      x += v * h;
    }
    out << x * 1e9 << "\n";
  }
}

}  // namespace nanoteleop::testing
