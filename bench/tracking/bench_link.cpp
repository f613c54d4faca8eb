// Link time per frame for ~900 particles in view: the grid candidate search
// against the brute-force O(N*M) search in the same process (identical links,
// see the unit test GridAndBruteForceGiveIdenticalLinks), with and without
// prediction. Run: bench_tracking [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "../../tests/tracking/flow_truth.hpp"
#include "../../tests/tracking/noisy_detections.hpp"
#include "ptv/tracking/link.hpp"

namespace {

using ptv::tracking::LinkParams;

// 832 x 640 px at phi 0.8 of 24.4 px disks: ~900 particles per frame, 50 frames,
// up to 4 px/frame, 0.1 px noise, 0.5% dropped, 3 false detections per frame.
const ptv::test::NoisyDetections& frames() {
  static const ptv::test::NoisyDetections det = [] {
    const auto truth = ptv::test::simple_flow_truth(832, 640, 12.2, 0.8, 50, 4.0, 3);
    return ptv::test::make_noisy_detections(truth, 0.1, 0.005, 3, 832, 640, 4);
  }();
  return det;
}

void BM_Link(benchmark::State& state, LinkParams::CandidateSearch search, bool predict) {
  const auto& det = frames();
  LinkParams p;
  p.candidate_search = search;
  p.predict = predict;
  std::size_t detections = 0;
  for (const auto& f : det.frames) detections += f.detections.size();
  for (auto _ : state) {
    ptv::tracking::Linker linker(p);
    for (const auto& f : det.frames) benchmark::DoNotOptimize(linker.add_frame(f));
    benchmark::DoNotOptimize(linker.finish());
  }
  const auto n_frames = static_cast<double>(det.frames.size());
  state.counters["particles_per_frame"] = static_cast<double>(detections) / n_frames;
  // Time per linked frame (inverse of this rate).
  state.counters["frames_per_s"] =
      benchmark::Counter(n_frames * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Link, grid_predict, LinkParams::CandidateSearch::grid, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Link, brute_force_predict, LinkParams::CandidateSearch::brute_force, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Link, grid_nopredict, LinkParams::CandidateSearch::grid, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Link, brute_force_nopredict, LinkParams::CandidateSearch::brute_force, false)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
