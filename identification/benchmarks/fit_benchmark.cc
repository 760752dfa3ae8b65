// Google Benchmark of the Hertz-paraboloid fit alone and of one real force curve end to end (issue 6 performance
// bar: read + preprocess + contact point + Hertz fit <= 0.5 ms per curve). Not a ctest; target
// identification_benchmarks (docs/performance.md). The end-to-end cases read tests/data/afm (NANOTELEOP_AFM_DIR
// overrides it); a case whose file is absent ends with an error, the others still run.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "common/random.h"
#include "identification/contact_point.h"
#include "identification/fit_indentation.h"
#include "identification/preprocess.h"
#include "identification/process_setup.h"
#include "identification/readers.h"

namespace {

using nanoteleop::identification::FitIndentation;
using nanoteleop::identification::IndentationFitOptions;

struct Curve {
  std::vector<double> x, f;
};

Curve MakeCurve(int n) {
  IndentationFitOptions o;
  o.geometry.tip_radius = 1e-6;
  nanoteleop::common::RandomGenerator rng(42);
  Curve c;
  for (int i = 0; i < n; ++i) {
    const double x = -500e-9 + 1000e-9 * i / (n - 1);
    c.x.push_back(x);
    c.f.push_back(nanoteleop::identification::CalcHertzParaboloidForce(5e3 / 0.75, 1e-6, x - 30e-9) +
                  20e-12 * rng.Normal());
  }
  return c;
}

void BM_HertzFit(benchmark::State& state) {
  const Curve c = MakeCurve(static_cast<int>(state.range(0)));
  IndentationFitOptions o;
  o.geometry.tip_radius = 1e-6;
  o.solver.compute_covariance = state.range(1) != 0;
  int iterations = 0;
  for (auto _ : state) {
    const auto r = FitIndentation(c.x, c.f, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.parameters.data());
  }
  state.counters["lm_iterations"] = iterations;
}
BENCHMARK(BM_HertzFit)
    ->ArgsProduct({{1000, 4000, 10000}, {0, 1}})
    ->ArgNames({"points", "covariance"})
    ->Unit(benchmark::kMicrosecond);

std::string AfmFile(const char* name) {
  const char* dir = std::getenv("NANOTELEOP_AFM_DIR");
  return std::string(dir != nullptr ? dir : NANOTELEOP_AFM_DATA_DIR) + "/" + name;
}

/// The file's path, or "" after ending the benchmark with an error when the file is absent.
std::string AfmFileOrSkip(benchmark::State& state, const char* name) {
  const std::string path = AfmFile(name);
  if (std::ifstream(path).good()) return path;
  state.SkipWithError((path + " absent").c_str());
  return "";
}

// The `identify hertz-paraboloid` pipeline without the CLI: read, preprocess (baseline, tip position), contact
// point (baseline-deviation), indentation, Hertz fit with standard errors (R = 20 nm).
void EndToEnd(benchmark::State& state, const char* name, double spring_constant) {
  namespace id = nanoteleop::identification;
  const std::string path = AfmFileOrSkip(state, name);
  if (path.empty()) return;
  id::ReaderOptions reader;
  if (spring_constant > 0.0) reader.spring_constant_N_per_m = spring_constant;
  id::IndentationFitOptions fit;
  fit.geometry.tip_radius = 20e-9;
  fit.contact_point = id::ParameterSetting::Free(0.0);
  fit.baseline = id::ParameterSetting::Fixed(0.0);
  int points = 0;
  for (auto _ : state) {
    const id::PreprocessedCurve pre = id::Preprocess(id::ReadAfmCurve(path, reader));
    const id::ContactPoint contact = id::CalcContactPoint(pre);
    const std::vector<double> indentation = id::CalcIndentation(pre.approach(), contact.tip_position_m);
    const auto r = FitIndentation(indentation, pre.approach().force_N, fit);
    points = r.num_points;
    benchmark::DoNotOptimize(r.parameters.data());
  }
  state.counters["points"] = points;
}
BENCHMARK_CAPTURE(EndToEnd, ibw, "fmt-igor-fd_U3_3_p10004.ibw", 0.0)->Unit(benchmark::kMicrosecond);

// The same pipeline phase by phase (each case times one phase on the outputs of the ones before it), so a change
// of one phase shows in its own row: read, preprocess (baseline + tip position), contact point, indentation + fit.
enum class Phase { kRead, kPreprocess, kContactPoint, kFit };

void EndToEndPhase(benchmark::State& state, const char* name, Phase phase) {
  namespace id = nanoteleop::identification;
  const std::string path = AfmFileOrSkip(state, name);
  if (path.empty()) return;
  const id::ReaderOptions reader;
  id::IndentationFitOptions fit;
  fit.geometry.tip_radius = 20e-9;
  fit.contact_point = id::ParameterSetting::Free(0.0);
  fit.baseline = id::ParameterSetting::Fixed(0.0);
  const id::AfmCurve curve = id::ReadAfmCurve(path, reader);
  const id::PreprocessedCurve pre = id::Preprocess(curve);
  const id::ContactPoint contact = id::CalcContactPoint(pre);
  for (auto _ : state) {
    switch (phase) {
      case Phase::kRead:
        benchmark::DoNotOptimize(id::ReadAfmCurve(path, reader).segments.data());
        break;
      case Phase::kPreprocess:
        benchmark::DoNotOptimize(id::Preprocess(curve).approach().force_N.data());
        break;
      case Phase::kContactPoint:
        benchmark::DoNotOptimize(id::CalcContactPoint(pre).tip_position_m);
        break;
      case Phase::kFit: {
        const std::vector<double> indentation = id::CalcIndentation(pre.approach(), contact.tip_position_m);
        benchmark::DoNotOptimize(FitIndentation(indentation, pre.approach().force_N, fit).parameters.data());
        break;
      }
    }
  }
}
BENCHMARK_CAPTURE(EndToEndPhase, ibw_read, "fmt-igor-fd_U3_3_p10004.ibw", Phase::kRead)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(EndToEndPhase, ibw_preprocess, "fmt-igor-fd_U3_3_p10004.ibw", Phase::kPreprocess)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(EndToEndPhase, ibw_contact_point, "fmt-igor-fd_U3_3_p10004.ibw", Phase::kContactPoint)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(EndToEndPhase, ibw_fit, "fmt-igor-fd_U3_3_p10004.ibw", Phase::kFit)
    ->Unit(benchmark::kMicrosecond);

// The JPK sample's approach does not reach the sample (no contact to fit): read + preprocess only.
void ReadAndPreprocess(benchmark::State& state, const char* name, double spring_constant) {
  namespace id = nanoteleop::identification;
  const std::string path = AfmFileOrSkip(state, name);
  if (path.empty()) return;
  id::ReaderOptions reader;
  if (spring_constant > 0.0) reader.spring_constant_N_per_m = spring_constant;
  for (auto _ : state) {
    const id::PreprocessedCurve pre = id::Preprocess(id::ReadAfmCurve(path, reader));
    benchmark::DoNotOptimize(pre.approach().force_N.data());
  }
}
BENCHMARK_CAPTURE(ReadAndPreprocess, ibw, "fmt-igor-fd_U3_3_p10004.ibw", 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(ReadAndPreprocess, jpk, "fmt-jpk-fd_single-modified_2023.jpk-force", 0.1)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

// As the nanoteleop program does at start (identification/process_setup.h). NANOTELEOP_DEFAULT_MALLOC=1 skips it
// (for the before/after comparison in docs/performance.md).
int main(int argc, char** argv) {
  if (std::getenv("NANOTELEOP_DEFAULT_MALLOC") == nullptr) nanoteleop::identification::ConfigureProcessForFits();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
