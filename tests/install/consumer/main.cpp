// Uses the installed libptv: a table of physical trajectories made here, its
// region A statistics through the library's pipeline, an H5MD round trip
// through io, and a DEM scene parsed from text. Exit status 0 when the
// numbers are those the construction implies.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ptv/core/config.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/pipeline/stats.hpp"

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "consumer_tmp";
  std::filesystem::create_directories(dir);
  int failures = 0;
  auto expect = [&](bool ok, const char* what, double got) {
    std::printf("%-52s %s (%g)\n", what, ok ? "ok" : "FAILED", got);
    failures += ok ? 0 : 1;
  };

  // 30 frames at 500 fps of a 5 x 4 lattice of beads, 8 mm apart, falling
  // together at 100 mm/s inside region A (x in [-25, 25] mm, y in [-30, 0] mm).
  ptv::Trajectories t;
  t.frame_interval_s = 0.002;
  for (std::int64_t f = 0; f < 30; ++f)
    for (std::int64_t i = 0; i < 20; ++i) {
      const double time = 0.002 * static_cast<double>(f);
      t.points.push_back({f, time, i, -16.0 + 8.0 * static_cast<double>(i % 5),
                          -28.0 + 8.0 * static_cast<double>(i / 5) + 100.0 * time, 3.175});
    }
  ptv::pipeline::StatsOptions o;
  o.tracks = "in memory";
  const auto r = ptv::pipeline::compute_stats(ptv::pipeline::physical_stats_input(t, nullptr, o, "in memory"), o);
  const double vy = r.stats.mean_vy_mm_s.value_or(NAN), tgx = r.stats.tgx_mm2_s2.value_or(NAN);
  expect(std::fabs(vy - 100.0) < 1e-6, "mean Vy of a rigid fall at 100 mm/s", vy);
  expect(std::fabs(tgx) < 1e-6, "Tgx of a rigid fall (no fluctuation)", tgx);

  const auto file = dir / "t.h5";
  ptv::io::write_trajectories_h5(file, t, nullptr, {{"note", "consumer"}}, {});
  const auto back = ptv::io::read_trajectories_h5(file);
  bool same = back.trajectories.points.size() == t.points.size();
  for (std::size_t k = 0; same && k < t.points.size(); ++k)
    same = back.trajectories.points[k].x_mm == t.points[k].x_mm && back.trajectories.points[k].y_mm == t.points[k].y_mm;
  expect(same, "H5MD round trip through the installed io", static_cast<double>(back.trajectories.points.size()));

  const auto scene = ptv::dem::scene_from_config(
      ptv::Config::parse("[box]\nwidth = 12.0\nheight = 30.0\n[grains]\ncount = 150\n[exit]\nspheres_removed = 3\n",
                         "consumer scene"));
  expect(scene.n_grains == 150 && scene.exit_spheres == 3, "DEM scene parsed by the installed dem", scene.n_grains);
  return failures == 0 ? 0 : 1;
}
