// Grain-steps per second of the DEM on a dense packing of the paper's silo,
// per compiled effect set, so the cost of each effect shows as a ratio.
//
//   bench_dem --benchmark_counters_tabular=true
//
// The *_wall variants time wall seconds of 1 and 2 threads (the 2-thread
// speed-up is their ratio; it needs two idle cores to mean anything).
//
// The packing: the scene's 1900 grains on a hexagonal lattice (pitch 1.0 d)
// over the floor of silo_W25 (34 d box, exit closed), grains overlapping the
// obstacle removed, relaxed under gravity for 2 time units before timing, so
// every grain has ~6 contacts as in a settled bed. Soft contacts (kn = 2e5,
// dt = 4e-4) as in the sample scenes.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "ptv/dem/integrator.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem/silo.hpp"

using namespace ptv::dem;

namespace {

World dense_packing(bool obstacle, int n_grains) {
  Scene s = scene_from_config(ptv::Config::parse("", "bench"));
  if (obstacle) {
    s.obstacle = ObstacleShape::bar;
    s.obstacle_height_mm = 45;
  }
  std::mt19937_64 rng(1);
  World w = build_silo(s, rng);  // floor, plug (exit closed), obstacle, walls
  w.grains = Grains{};
  const double pitch = 1.0, row = std::sqrt(3.0) / 2;
  int id = 0;
  for (int r = 0; id < n_grains; ++r) {
    const double y = 1.0 + 0.5 + r * row;
    for (double x = 0.5 + 0.5 * (r % 2); x <= s.box_width_d - 0.5 && id < n_grains; x += pitch) {
      bool free = true;
      for (std::size_t k = 0; k < w.fixed.size(); ++k)
        if (w.fixed.kind[k] == FixedSpheres::obstacle && std::hypot(x - w.fixed.x[k], y - w.fixed.y[k]) < 1.0)
          free = false;
      if (free) w.grains.add(x, y, 0.5, unit_density, id++);
    }
  }
  return w;
}

void run_bench(benchmark::State& state, Law law, bool friction, bool obstacle, int threads = 1) {
  World w = dense_packing(obstacle, 1900);
  ContactParams p;
  p.law = law;
  p.kn = 2e5;
  p.kt = 2.0 / 7 * p.kn;
  p.gn = law == Law::hertz ? 29.32 : 58.5;  // softened 1850 (1e-3)^0.6 (Hertz), ^0.5 (Hooke)
  p.gt = p.gn / 2;
  p.friction = friction;
  IntegratorOptions o;
  o.dt = 4e-4;
  o.threads = threads;
  auto integ = make_integrator(w, p, o);
  integ->run(5000);  // relax
  const std::int64_t steps = 200;
  for (auto _ : state) integ->run(steps);
  const double gs = static_cast<double>(w.grains.size()) * static_cast<double>(steps);
  state.counters["grain_steps_per_s"] =
      benchmark::Counter(gs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["grains"] = static_cast<double>(w.grains.size());
  state.counters["contacts"] = static_cast<double>(integ->touching_grain_pairs().size());
}

}  // namespace

BENCHMARK_CAPTURE(run_bench, hooke_frictionless, Law::hooke, false, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_bench, hooke_friction, Law::hooke, true, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_bench, hertz_frictionless, Law::hertz, false, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_bench, hertz_friction, Law::hertz, true, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_bench, hooke_frictionless_bar45, Law::hooke, false, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_bench, hertz_friction_bar45, Law::hertz, true, true)->Unit(benchmark::kMillisecond);
// Both cores (IntegratorOptions::threads = 2), against hertz_friction; wall
// time (UseRealTime), as CPU time sums the threads.
BENCHMARK_CAPTURE(run_bench, hertz_friction_1thread_wall, Law::hertz, true, false, 1)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run_bench, hertz_friction_2threads_wall, Law::hertz, true, false, 2)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
