// Helper of bench/dem_vs_lammps/run.sh: our DEM's side of the comparison.
//
//   dem_vs_lammps prepare SCENE WORKDIR   settle the scene's grains with the exit
//       closed (our DEM), write WORKDIR/settled.state (our binary world) and
//       WORKDIR/settled.data (the same packing as a LAMMPS data file, LAMMPS frame:
//       x in [-17, 17], floor surface y = 0)
//   dem_vs_lammps time SCENE WORKDIR STEPS [THREADS]   load settled.state, step
//       STEPS times on THREADS threads (default 1) with a fresh contact history
//       (as LAMMPS starts from read_data), print wall and CPU time and
//       grain-steps/s (CPU time summed over the threads)
//   dem_vs_lammps discharge SCENE WORKDIR STEPS EVERY DUMPFILE   load settled.state,
//       open the exit (the plug spheres off), discharge STEPS steps with a fresh
//       contact history (as LAMMPS does from settled.data, silo_discharge_data.in),
//       dropping grains 1 d below the floor spheres, and write a LAMMPS-style
//       dump every EVERY steps (LAMMPS frame, ids = our id + 1), so that both
//       codes' discharges from the SAME packing go through `ptv import-lammps`
//       and `ptv stats` alike (same_packing.sh)
//
// Units d = m = g = 1 throughout. Our DEM frame has the left wall at x = 0 and
// the floor surface at y = 1 (silo.hpp); the data file shifts by (-x_axis, -1).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "ptv/dem/integrator.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem/silo.hpp"
#include "ptv/dem/world.hpp"

namespace fs = std::filesystem;
using namespace ptv::dem;

namespace {

/// FNV-1a over the bytes of positions, velocities and spins: equal hashes mean
/// bit-identical states (to check that a speed-up did not change the physics).
std::uint64_t state_hash(const World& w) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::vector<double>& v) {
    for (double d : v) {
      std::uint64_t b;
      std::memcpy(&b, &d, sizeof b);
      for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xff)) * 1099511628211ull;
    }
  };
  mix(w.grains.x); mix(w.grains.y); mix(w.grains.vx); mix(w.grains.vy); mix(w.grains.omega);
  return h;
}

// LAMMPS data file (atom_style sphere): grains type 1 (ids 1..N, = our id + 1),
// active fixed spheres type 2 (floor, obstacle) and 3 (the exit plug: the exit
// stays closed until an input deletes type 3).
void write_lammps_data(const fs::path& path, const World& w, const SiloGeometry& g, const Scene& s) {
  std::ofstream out(path);
  const double ox = g.x_axis, oy = g.y_floor_surface;
  std::size_t n_fixed = 0;
  for (std::size_t k = 0; k < w.fixed.size(); ++k) n_fixed += w.fixed.active[k] ? 1 : 0;
  out << "LAMMPS data file: settled packing from libptv's DEM (" << s.source << "), exit closed\n\n"
      << w.grains.size() + n_fixed << " atoms\n3 atom types\n\n"
      << -s.box_width_d / 2 << " " << s.box_width_d / 2 << " xlo xhi\n-4 " << s.box_height_d << " ylo yhi\n"
      << "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  char buf[256];
  // density 6/pi: mass 1 for d = 1 if LAMMPS uses the sphere volume; the input sets mass 1 anyway.
  for (std::size_t i = 0; i < w.grains.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%lld 1 %.17g %.17g %.17g %.17g 0\n", static_cast<long long>(w.grains.id[i] + 1),
                  2 * w.grains.radius[i], unit_density, w.grains.x[i] - ox, w.grains.y[i] - oy);
    out << buf;
  }
  long long id = static_cast<long long>(w.grains.size()) + 1000000;  // fixed ids far from grain ids
  for (std::size_t k = 0; k < w.fixed.size(); ++k) {
    if (!w.fixed.active[k]) continue;
    std::snprintf(buf, sizeof buf, "%lld %d %.17g %.17g %.17g %.17g 0\n", id++,
                  w.fixed.kind[k] == FixedSpheres::plug ? 3 : 2, 2 * w.fixed.radius[k], unit_density,
                  w.fixed.x[k] - ox, w.fixed.y[k] - oy);
    out << buf;
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < w.grains.size(); ++i) {
    const double om = w.grains.omega.empty() ? 0.0 : w.grains.omega[i];
    std::snprintf(buf, sizeof buf, "%lld %.17g %.17g 0 0 0 %.17g\n", static_cast<long long>(w.grains.id[i] + 1),
                  w.grains.vx[i], w.grains.vy[i], om);
    out << buf;
  }
  id = static_cast<long long>(w.grains.size()) + 1000000;
  for (std::size_t k = 0; k < w.fixed.size(); ++k)
    if (w.fixed.active[k]) out << id++ << " 0 0 0 0 0 0\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

int prepare(const Scene& s, const fs::path& dir) {
  fs::create_directories(dir);
  std::mt19937_64 rng(s.seed);
  World w = build_silo(s, rng);
  const SiloGeometry g = silo_geometry(s);
  auto integ = make_integrator(w, s.contact, integrator_options(s));
  const auto chunk = std::max<std::int64_t>(1, std::llround(0.5 / s.dt_sqrt_d_g));
  const double n = static_cast<double>(w.grains.size());
  double ke = 0;
  for (;;) {
    integ->run(chunk);
    ke = integ->kinetic_energy() / n;
    if (std::fmod(w.time + 1e-9, 5.0) < 0.5)
      std::fprintf(stderr, "settling: t = %.1f sqrt(d/g), KE/grain = %.3g\n", w.time, ke);
    const bool settled = w.time >= s.fill_min_time_sqrt_d_g && ke < s.settle_ke_per_grain_mgd;
    if (settled || w.time >= s.fill_max_time_sqrt_d_g) break;
  }
  double top = 0;
  for (double y : w.grains.y) top = std::max(top, y - g.y_floor_surface);
  std::printf("settled (exit closed): %zu grains, t = %.2f sqrt(d/g) (%lld steps of dt %g), KE/grain %.3g m g d, "
              "top grain centre %.2f d above the floor\n",
              w.grains.size(), w.time, static_cast<long long>(w.step), s.dt_sqrt_d_g, ke, top);
  if (top + 0.5 > s.box_height_d) throw std::runtime_error("bed higher than the LAMMPS box");
  {
    std::ofstream st(dir / "settled.state", std::ios::binary);
    save_world(st, w);
  }
  write_lammps_data(dir / "settled.data", w, g, s);
  std::printf("wrote %s and %s\n", (dir / "settled.state").c_str(), (dir / "settled.data").c_str());
  return 0;
}

int time_steps(const Scene& s, const fs::path& dir, std::int64_t steps, int threads) {
  World w;
  {
    std::ifstream st(dir / "settled.state", std::ios::binary);
    if (!st) throw std::runtime_error("no " + (dir / "settled.state").string() + ": run prepare first");
    load_world(st, w);
  }
  auto integ = make_integrator(w, s.contact, integrator_options(s, threads));
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  integ->run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double gs = static_cast<double>(w.grains.size()) * static_cast<double>(steps);
  std::printf("ours: %zu grains, %lld steps, %d thread%s, wall %.3f s, cpu %.3f s, grain-steps/s wall %.4g cpu %.4g, "
              "KE/grain %.3g, state hash %016llx\n",
              w.grains.size(), static_cast<long long>(steps), threads, threads == 1 ? "" : "s", wall, cpu, gs / wall, gs / cpu,
              integ->kinetic_energy() / static_cast<double>(w.grains.size()),
              static_cast<unsigned long long>(state_hash(w)));
  return 0;
}

// One block of a LAMMPS text dump (id x y vx vy radius, LAMMPS frame).
void dump_block(std::ofstream& out, const World& w, const SiloGeometry& g, std::int64_t step, double box_w, double box_h) {
  out << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << w.grains.size() << "\nITEM: BOX BOUNDS ff ff pp\n"
      << -box_w / 2 << " " << box_w / 2 << "\n-4 " << box_h << "\n-0.5 0.5\nITEM: ATOMS id x y vx vy radius\n";
  char buf[200];
  for (std::size_t i = 0; i < w.grains.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%lld %.10g %.10g %.10g %.10g %.10g\n", static_cast<long long>(w.grains.id[i] + 1),
                  w.grains.x[i] - g.x_axis, w.grains.y[i] - g.y_floor_surface, w.grains.vx[i], w.grains.vy[i],
                  w.grains.radius[i]);
    out << buf;
  }
}

int discharge(const Scene& s, const fs::path& dir, std::int64_t steps, std::int64_t every, const fs::path& dump) {
  World w;
  {
    std::ifstream st(dir / "settled.state", std::ios::binary);
    if (!st) throw std::runtime_error("no " + (dir / "settled.state").string() + ": run prepare first");
    load_world(st, w);
  }
  const SiloGeometry g = silo_geometry(s);
  for (std::size_t k = 0; k < w.fixed.size(); ++k)
    if (w.fixed.kind[k] == FixedSpheres::plug) w.fixed.active[k] = 0;
  const std::vector<double> omega = w.grains.omega;  // make_integrator zeroes the spins: put them back
  auto integ = make_integrator(w, s.contact, integrator_options(s));  // fresh history, as LAMMPS from read_data
  if (omega.size() == w.grains.omega.size()) w.grains.omega = omega;
  integ->refresh();
  std::ofstream out(dump);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t n0 = w.grains.size();
  for (std::int64_t done = 0;; done += every) {
    // Drop grains more than removal_depth below the floor spheres' bottom (y < -removal_depth).
    std::vector<std::uint8_t> gone(w.grains.size(), 0);
    bool any = false;
    for (std::size_t i = 0; i < w.grains.size(); ++i)
      if (w.grains.y[i] < -s.removal_depth_d) gone[i] = 1, any = true;
    if (any) integ->remove_grains(gone);
    dump_block(out, w, g, done, s.box_width_d, s.box_height_d);
    if (done + every > steps) break;
    integ->run(every);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("ours: discharge from %s: %zu of %zu grains left after %lld steps, wall %.1f s\n",
              (dir / "settled.state").c_str(), w.grains.size(), n0, static_cast<long long>(steps), wall);
  if (!out) throw std::runtime_error("cannot write " + dump.string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "prepare" && argc == 4) return prepare(load_scene(argv[2]), argv[3]);
    if (mode == "time" && (argc == 5 || argc == 6))
      return time_steps(load_scene(argv[2]), argv[3], std::stoll(argv[4]), argc == 6 ? std::stoi(argv[5]) : 1);
    if (mode == "discharge" && argc == 7)
      return discharge(load_scene(argv[2]), argv[3], std::stoll(argv[4]), std::stoll(argv[5]), argv[6]);
    std::fprintf(stderr, "usage: dem_vs_lammps prepare SCENE WORKDIR | time SCENE WORKDIR STEPS [THREADS] | "
                         "discharge SCENE WORKDIR STEPS EVERY DUMPFILE\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_vs_lammps: %s\n", e.what());
    return 1;
  }
}
