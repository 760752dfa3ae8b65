// Google Benchmark of `nanoteleop identify` batch throughput (issue 6: "batch throughput scales with cores"): the
// pipeline the program runs per file (identification/pipeline.h IdentifyForceCurve: read, preprocess, contact
// point, Hertz fit with standard errors) over 64 copies of the real .ibw curve through IdentifyFiles, the CLI's
// --jobs scheduler, on 1 and 2 threads. Counter `curves_per_s`; the ratio of the two rows is the scaling. Reads
// tests/data/afm (NANOTELEOP_AFM_DIR overrides it) and is skipped when the file is absent. Not a ctest
// (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "identification/pipeline.h"
#include "identification/process_setup.h"

namespace {

void BatchIdentify(benchmark::State& state) {
  namespace identification = nanoteleop::identification;
  const char* dir = std::getenv("NANOTELEOP_AFM_DIR");
  const std::string path =
      std::string(dir != nullptr ? dir : NANOTELEOP_AFM_DATA_DIR) + "/fmt-igor-fd_U3_3_p10004.ibw";
  if (!std::ifstream(path).good()) {
    state.SkipWithError((path + " absent").c_str());
    return;
  }
  identification::IdentifyOptions options;
  options.model = "hertz-paraboloid";
  options.tip_radius_m = 20e-9;
  const std::vector<std::string> files(64, path);
  const auto jobs = static_cast<unsigned>(state.range(0));
  std::size_t fitted = 0;
  for (auto _ : state) {
    const std::vector<identification::FileOutcome> outcomes = identification::IdentifyFiles(
        files, jobs, [&](const std::string& file) { return identification::IdentifyForceCurve(file, options); });
    for (const identification::FileOutcome& outcome : outcomes) fitted += outcome.outcome.has_value();
  }
  state.counters["curves_per_s"] = benchmark::Counter(static_cast<double>(fitted), benchmark::Counter::kIsRate);
  state.counters["failed"] = static_cast<double>(files.size() * state.iterations() - fitted);
}
BENCHMARK(BatchIdentify)->Arg(1)->Arg(2)->ArgName("jobs")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// As the nanoteleop program does at start (identification/process_setup.h).
int main(int argc, char** argv) {
  nanoteleop::identification::ConfigureProcessForFits();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
