// Cost of `ptv flowrate` on long load-cell series (issue 14.14: 1e6 rows took
// minutes). Read the cases against each other, e.g.
//   build/bench/flow/bench_flow --benchmark_min_time=0.5
// BM_ReadSeries (the CSV reader on 1e6 rows) is the baseline; analysis and
// figure data should cost a small multiple of it, and must not grow with the
// number of flow episodes at a fixed length (compare /10 with /2000).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "ptv/flow/figures.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/mass_series.hpp"

namespace {

constexpr int kRows = 1000000;  // 100 Hz for 10^4 s

// Flowing (100 g/s) and stopped stretches alternating, `episodes` of each, noise 0.1 g.
ptv::flow::MassSeries series(int episodes) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<double> t(kRows), m(kRows);
  const int period = kRows / episodes;
  double mass = 0;
  for (int i = 0; i < kRows; ++i) {
    t[i] = i * 0.01;
    if (i % period < period * 3 / 5) mass += 1.0;  // flowing 60% of each period
    m[i] = mass + noise(rng);
  }
  return ptv::flow::make_series(std::move(t), std::move(m), "bench");
}

const std::filesystem::path& csv_file() {
  static const std::filesystem::path p = [] {
    auto path = std::filesystem::temp_directory_path() / "ptv_bench_flow_series.csv";
    const auto s = series(10);
    ptv::flow::write_mass_series(path, s);
    return path;
  }();
  return p;
}

void BM_ReadSeries(benchmark::State& st) {
  const auto& p = csv_file();  // written outside the timed loop
  for (auto _ : st) benchmark::DoNotOptimize(ptv::flow::read_mass_series(p));
  st.SetItemsProcessed(st.iterations() * kRows);
}

void BM_AnalyseFlow(benchmark::State& st) {
  const auto s = series(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(ptv::flow::analyse_flow(s));
  st.SetItemsProcessed(st.iterations() * kRows);
}

// The figure's data files (series, per-episode fits and residuals), without
// gnuplot (main() hides it): the part whose cost grew with episodes x samples.
void BM_FigureData(benchmark::State& st) {
  const auto s = series(static_cast<int>(st.range(0)));
  const auto r = ptv::flow::analyse_flow(s);
  const auto dir = std::filesystem::temp_directory_path() / "ptv_bench_flow_figure";
  std::filesystem::create_directories(dir);
  for (auto _ : st) benchmark::DoNotOptimize(ptv::flow::plot_flow_series(s, r, dir / "flowrate.png"));
  st.SetItemsProcessed(st.iterations() * kRows);
  st.counters["episodes"] = static_cast<double>(r.episodes.size());
}

}  // namespace

BENCHMARK(BM_ReadSeries)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyseFlow)->Arg(10)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FigureData)->Arg(10)->Arg(2000)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  ::setenv("PATH", "/nonexistent", 1);  // no gnuplot: data and script only (render() warns once)
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
