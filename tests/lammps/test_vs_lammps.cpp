// Our DEM against LAMMPS (validation, opt-in: ctest -L validation; skipped when
// `lmp` is not on PATH). Six grains, flat side walls, one fixed sphere,
// Hertz with friction, gravity: the same initial state (positions, velocities,
// spins) is given to both codes through their public inputs (our World +
// make_integrator; a LAMMPS data file), both take 600 steps of dt = 4e-4
// (several collisions each, including grain-fixed and grain-wall with
// tangential slip), and the states every 50 steps must agree to the target
// 1e-12 d in position, 1e-10 sqrt(gd) in velocity, 1e-9 sqrt(g/d) in spin, and
// to a regression guard ~10x the measured round-off (below). The two
// codes implement the same equations in the same order (LAMMPS gran/hertz/history,
// fix wall/gran, fix nve/sphere), so the difference is floating-point round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ptv/dem/integrator.hpp"
#include "ptv/dem/world.hpp"

namespace fs = std::filesystem;
using namespace ptv::dem;

namespace {

struct State {
  double x, y, vx, vy, omega;
};

// The initial state (LAMMPS frame = our frame here: walls at x = -5 and 5,
// fixed sphere at the origin, y up, gravity 1 along -y). d = 1, m = 1.
const std::vector<State> kStart = {
    {0.0, 1.05, 0.1, -1.0, 0.5},    // onto the fixed sphere, off-centre, spinning
    {-2.0, 2.0, 1.5, 0.2, 0.0},     // head-on-ish with the next one
    {-0.8, 2.3, -1.5, 0.0, -1.0},
    {4.4, 1.0, 1.0, 0.5, 2.0},      // into the right wall with tangential slip
    {1.1, 1.3, -1.0, 0.0, 0.0},     // into grain 0 while it sits on the fixed sphere
    {-4.45, 3.0, -0.3, -0.8, 0.0},  // drifts into the left wall (contact after ~420 steps)
};
constexpr double kKn = 2e5, kGn = 29.32, kDt = 4e-4, kMu = 0.36, kMuWall = 0.5;
constexpr int kSteps = 600, kEvery = 50;

bool have_lmp() { return std::system("command -v lmp >/dev/null 2>&1") == 0; }

void write_lammps_inputs(const fs::path& dir) {
  std::ofstream d(dir / "start.data");
  d << "six grains, one fixed sphere\n\n" << kStart.size() + 1 << " atoms\n2 atom types\n\n"
    << "-5 5 xlo xhi\n-5 5 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  d.precision(17);
  for (std::size_t i = 0; i < kStart.size(); ++i)
    d << i + 1 << " 1 1.0 1.9098593171027440 " << kStart[i].x << ' ' << kStart[i].y << " 0\n";
  d << kStart.size() + 1 << " 2 1.0 1.9098593171027440 0 0 0\n\nVelocities\n\n";
  for (std::size_t i = 0; i < kStart.size(); ++i)
    d << i + 1 << ' ' << kStart[i].vx << ' ' << kStart[i].vy << " 0 0 0 " << kStart[i].omega << '\n';
  d << kStart.size() + 1 << " 0 0 0 0 0 0\n";
  d.close();
  std::ofstream in(dir / "in.six");
  in.precision(17);  // kt = 2/7 kn must reach LAMMPS to the last digit
  in << "units lj\ndimension 2\natom_style sphere\nboundary f f p\ncomm_modify vel yes\n"
     << "read_data start.data\nset type * mass 1.0\ngroup grains type 1\ngroup fixed type 2\n"
     << "pair_style gran/hertz/history " << kKn << ' ' << 2.0 / 7.0 * kKn << ' ' << kGn << ' ' << kGn / 2 << ' ' << kMu
     << " 1\npair_coeff * *\nneighbor 0.2 bin\nneigh_modify delay 0 exclude type 2 2\ntimestep " << kDt << "\n"
     << "fix f fixed freeze\nfix i grains nve/sphere\nfix g grains gravity 1.0 vector 0 -1 0\n"
     << "fix w grains wall/gran hertz/history " << kKn << ' ' << 2.0 / 7.0 * kKn << ' ' << kGn << ' ' << kGn / 2
     << ' ' << kMuWall << " 1 xplane -5.0 5.0\nfix e all enforce2d\n"
     << "dump d grains custom " << kEvery << " dump.six id x y vx vy omegaz\n"
     << "dump_modify d sort id format float %.17g\nthermo 100\nrun " << kSteps << "\n";
}

// step -> states by id (0-based) from the test's own dump layout.
std::map<long, std::vector<State>> read_lammps_dump(const fs::path& p) {
  std::map<long, std::vector<State>> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (line != "ITEM: TIMESTEP") continue;
    long step = 0;
    std::size_t n = 0;
    in >> step;
    std::getline(in, line);
    std::getline(in, line);  // NUMBER OF ATOMS
    in >> n;
    std::getline(in, line);
    for (int k = 0; k < 5; ++k) std::getline(in, line);  // BOX BOUNDS + 3 + ATOMS header
    std::vector<State> s(n);
    for (std::size_t a = 0; a < n; ++a) {
      long id = 0;
      State st{};
      in >> id >> st.x >> st.y >> st.vx >> st.vy >> st.omega;
      s.at(static_cast<std::size_t>(id - 1)) = st;
    }
    out[step] = s;
  }
  return out;
}

}  // namespace

TEST(DemVsLammps, SixGrainsWallsFixedSphereHertzFriction) {
  if (!have_lmp()) GTEST_SKIP() << "LAMMPS (lmp) not on PATH: apt-get install -y lammps";
  const fs::path dir = fs::path(PTV_TEST_TMP) / "vs_lammps";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_lammps_inputs(dir);
  const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 lmp -in in.six -log lmp.log -screen none";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (dir / "lmp.log");
  const auto ref = read_lammps_dump(dir / "dump.six");
  ASSERT_EQ(ref.size(), static_cast<std::size_t>(kSteps / kEvery + 1));

  World w;
  w.walls.enabled = true;
  w.walls.x_left = -5;
  w.walls.x_right = 5;
  w.gravity = 1.0;
  for (std::size_t i = 0; i < kStart.size(); ++i) {
    w.grains.add(kStart[i].x, kStart[i].y, 0.5, unit_density, static_cast<std::int64_t>(i));
    w.grains.vx[i] = kStart[i].vx;
    w.grains.vy[i] = kStart[i].vy;
  }
  w.fixed.add(0, 0, 0.5, FixedSpheres::obstacle);
  ContactParams p;
  p.law = Law::hertz;
  p.kn = kKn;
  p.kt = 2.0 / 7.0 * kKn;
  p.gn = kGn;
  p.gt = kGn / 2;
  p.friction = true;
  p.mu_grain = kMu;
  p.mu_fixed = kMu;
  p.mu_wall = kMuWall;
  IntegratorOptions o;
  o.dt = kDt;
  auto integ = make_integrator(w, p, o);
  for (std::size_t i = 0; i < kStart.size(); ++i) w.grains.omega.at(i) = kStart[i].omega;
  integ->refresh();

  double worst_x = 0, worst_v = 0, worst_w = 0;
  for (int step = 0; step <= kSteps; step += kEvery) {
    if (step > 0) integ->run(kEvery);
    const auto& r = ref.at(step);
    ASSERT_EQ(r.size(), w.grains.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      worst_x = std::max({worst_x, std::abs(w.grains.x[i] - r[i].x), std::abs(w.grains.y[i] - r[i].y)});
      worst_v = std::max({worst_v, std::abs(w.grains.vx[i] - r[i].vx), std::abs(w.grains.vy[i] - r[i].vy)});
      worst_w = std::max(worst_w, std::abs(w.grains.omega[i] - r[i].omega));
    }
  }
  // Two tiers (docs/dem.md, "Test tolerances"). Target: round-off level after
  // 600 steps of a colliding, sliding scene (1e-12 d, 1e-10 sqrt(gd), 1e-9
  // sqrt(g/d)). Regression guard: ~10x the measured worst (2026-12-17:
  // 2.8e-18 d, 1.1e-16 sqrt(gd), 3.3e-16 sqrt(g/d)).
  EXPECT_LE(worst_x, 1e-12) << "target";
  EXPECT_LE(worst_v, 1e-10) << "target";
  EXPECT_LE(worst_w, 1e-9) << "target";
  EXPECT_LE(worst_x, 3e-17) << "regression guard";
  EXPECT_LE(worst_v, 1.5e-15) << "regression guard";
  EXPECT_LE(worst_w, 4e-15) << "regression guard";
  // The scene must actually collide: spins and velocities changed from the start.
  const auto& last = ref.at(kSteps);
  EXPECT_GT(std::abs(last[1].vx - kStart[1].vx), 0.5);      // grains 1, 2 collided
  EXPECT_GT(std::abs(last[3].omega - kStart[3].omega), 0.1);  // wall friction changed the spin
  EXPECT_GT(std::abs(last[0].vy - (kStart[0].vy - kSteps * kDt)), 0.3);  // fixed-sphere contact
  std::printf("max |ours - LAMMPS| over %d steps: position %.3g d, velocity %.3g sqrt(gd), spin %.3g sqrt(g/d)\n",
              kSteps, worst_x, worst_v, worst_w);
}
