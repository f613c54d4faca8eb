// Cost of rendering one 832 x 880 frame (phi 0.8, paper-scale disks) per
// appearance setting; compare each against BM_BackLitExact in the same run.
#include <benchmark/benchmark.h>

#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"

namespace {

const std::vector<ptv::synth::Disk>& disks() {
  static const auto d = [] {
    auto v = ptv::synth::dense_packing(832, 880, 6.35 / 2 / 0.26, 0.80, 1);
    for (auto& k : v) k.vx = 0, k.vy = 4.0;  // for the motion-blur case
    return v;
  }();
  return d;
}

void run(benchmark::State& state, const ptv::synth::RenderOptions& o) {
  std::int64_t frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ptv::synth::render_frame(disks(), o, frame++));
  state.SetItemsProcessed(state.iterations());
}

void BM_BackLitExact(benchmark::State& s) { run(s, {}); }
void BM_BackLitSupersample4(benchmark::State& s) {
  ptv::synth::RenderOptions o;
  o.supersample = 4;
  run(s, o);
}
void BM_FrontLit(benchmark::State& s) {
  ptv::synth::RenderOptions o;
  o.appearance.lighting = ptv::synth::Lighting::FrontLitSpecular;
  run(s, o);
}
void BM_PointLight(benchmark::State& s) {
  ptv::synth::RenderOptions o;
  o.appearance = ptv::synth::default_appearance(ptv::synth::Lighting::FrontLitPointLight);
  run(s, o);
}
void BM_DefocusSigma2(benchmark::State& s) {
  ptv::synth::RenderOptions o;
  o.appearance.blur_sigma_px = 2.0;
  run(s, o);
}
void BM_NoiseBlurGradient(benchmark::State& s) {
  ptv::synth::RenderOptions o;
  o.appearance.noise_sigma = 0.01, o.appearance.blur_sigma_px = 0.7, o.appearance.gradient = 0.2;
  run(s, o);
}
void BM_MotionBlurHalfFrame(benchmark::State& s) {
  ptv::synth::RenderOptions o;
  o.appearance.exposure_frames = 0.5;  // 2 px smear: 9 sub-positions
  run(s, o);
}
void BM_DensePacking(benchmark::State& s) {
  std::uint64_t seed = 1;
  for (auto _ : s) benchmark::DoNotOptimize(ptv::synth::dense_packing(832, 880, 12.21, 0.80, seed++));
}
void BM_LatticePacking(benchmark::State& s) {
  ptv::synth::LatticeOptions o;
  o.r_px = 12.21, o.grains = 4, o.vacancy_frac = 0.02, o.faults = 2;
  for (auto _ : s) benchmark::DoNotOptimize(ptv::synth::lattice_packing(832, 880, o)), ++o.seed;
}
void BM_FlowTracks50Frames(benchmark::State& s) {
  for (auto _ : s) benchmark::DoNotOptimize(ptv::synth::flow_tracks(416, 440, 12.21, 0.80, 50, 4.0, 1));
}

BENCHMARK(BM_BackLitExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BackLitSupersample4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrontLit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointLight)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefocusSigma2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NoiseBlurGradient)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionBlurHalfFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DensePacking)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LatticePacking)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlowTracks50Frames)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
