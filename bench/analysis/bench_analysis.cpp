// Cost of the statistics on a synthetic silo-like table (300 particles x 1000
// frames, 3e5 points). Compare the cases with each other (ratios), e.g.
//   build/bench/analysis/bench_analysis --benchmark_min_time=0.2
// BM_Velocities_Central is the baseline the others are read against.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "ptv/analysis/field.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/geometry.hpp"

namespace {

const ptv::Trajectories& table() {
  static const ptv::Trajectories table_ = [] {
    ptv::Trajectories t;
    t.frame_interval_s = 0.002;
    std::mt19937_64 rng(1);
    std::normal_distribution<double> g(0, 1);
    const int n = 300, frames = 1000;
    std::vector<double> x0(n), y0(n), vx(n), vy(n);
    for (int i = 0; i < n; ++i) {
      x0[i] = -50 + 100.0 * (i % 20) / 20;
      y0[i] = -100 + 6.5 * (i / 20);
      vx[i] = 50 * g(rng);
      vy[i] = 100 + 30 * g(rng);
    }
    for (int f = 0; f < frames; ++f)
      for (int i = 0; i < n; ++i) {
        const double s = f * 0.002;
        const double y = std::fmod(y0[i] + vy[i] * s + 100.0, 100.0) - 100.0;
        t.points.push_back({f, s, i, x0[i] + 5 * std::sin(vx[i] * s / 5), y, 3.175});
      }
    return t;
  }();
  return table_;
}

void BM_Velocities_Central(benchmark::State& st) {
  const auto& t = table();  // built outside the timed loop
  for (auto _ : st) benchmark::DoNotOptimize(ptv::analysis::compute_velocities(t, {}));
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(table().points.size()));
}
void BM_Velocities_SavitzkyGolay5(benchmark::State& st) {
  ptv::analysis::VelocityParams p;
  p.smoothing = ptv::analysis::SavitzkyGolay{5, 2};
  const auto& t = table();  // built outside the timed loop
  for (auto _ : st) benchmark::DoNotOptimize(ptv::analysis::compute_velocities(t, p));
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(table().points.size()));
}
void BM_RegionStats(benchmark::State& st) {
  const auto& t = table();  // built outside the timed loop
  for (auto _ : st) benchmark::DoNotOptimize(ptv::analysis::region_stats(t, ptv::analysis::StatsParams{}));
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(table().points.size()));
}
void BM_VelocityField(benchmark::State& st) {
  const auto& t = table();  // built outside the timed loop
  for (auto _ : st) benchmark::DoNotOptimize(ptv::analysis::velocity_field(t, ptv::analysis::StatsParams{}));
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(table().points.size()));
}
void BM_DiskRectArea(benchmark::State& st) {
  const ptv::Rect r{-25, 25, -30, 0};
  double x = -27;
  for (auto _ : st) {
    benchmark::DoNotOptimize(ptv::disk_rect_intersection_area(x, -1.0, 3.175, r));
    x = x > 27 ? -27 : x + 0.01;
  }
}

}  // namespace

BENCHMARK(BM_Velocities_Central)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Velocities_SavitzkyGolay5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegionStats)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VelocityField)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DiskRectArea);
BENCHMARK_MAIN();
