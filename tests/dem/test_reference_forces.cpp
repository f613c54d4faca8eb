// Reference forces in the style of LAMMPS's unittest/force-styles: for each
// contact law x friction, a stored table of contacts (positions, velocities,
// spins and shear history in; force, torques and history out) produced once
// by LAMMPS 29 Sep 2021 (Debian 12 `lammps`) with tests/dem/data/reference_forces.in
// and make_reference_forces.py, checked here without LAMMPS (docs/dem.md,
// "Reference forces"). 588 rows: 6 contacts (3 grain pairs, a grain on a
// frozen sphere, 2 grains on a flat wall) x 4 cases x 24-25 steps, sticking
// and sliding.
//
// Two tiers (docs/dem.md, "Test tolerances"):
//   target            |ours - LAMMPS| <= 1e-12 |F| (same formulas in double
//                     precision; only the order of operations differs)
//   regression guard  <= 4e-15 |F|, ~10x the measured worst (2026-12-17: force
//                     3.1e-16, torque 1.8e-16, history 3.5e-16 relative)
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ptv/dem/contact.hpp"

using namespace ptv::dem;

namespace {

struct Row {
  std::map<std::string, std::string> text;
  std::map<std::string, double> v;
};

std::vector<Row> read_table() {
  std::ifstream in(std::string(PTV_SOURCE_DIR) + "/tests/dem/data/reference_forces.csv");
  EXPECT_TRUE(in.good()) << "tests/dem/data/reference_forces.csv missing";
  std::string line;
  std::vector<std::string> cols;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (cols.empty()) {
      cols = cells;
      continue;
    }
    Row r;
    for (std::size_t k = 0; k < cols.size() && k < cells.size(); ++k) {
      if (k < 4) r.text[cols[k]] = cells[k];
      else r.v[cols[k]] = std::stod(cells[k]);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

struct Errors {
  double force = 0, torque = 0, shear = 0;
  int rows = 0, sliding = 0;
};

template <class Normal, class Friction>
ContactForce evaluate(const Row& r, double shear[2]) {
  auto v = [&](const char* k) { return r.v.at(k); };
  const std::string kind = r.text.at("kind");
  ContactGeometry c;
  c.dx = v("xi") - v("xj");
  c.dy = kind == "wall" ? 0.0 : v("yi") - v("yj");
  c.rsq = c.dx * c.dx + c.dy * c.dy;
  c.radsum = v("ri") + v("rj");
  c.vrx = v("vxi") - v("vxj");
  c.vry = v("vyi") - v("vyj");
  c.wsum = v("ri") * v("wi") + v("rj") * v("wj");
  c.meff = kind == "pair" ? v("mi") * v("mj") / (v("mi") + v("mj")) : v("mi");
  c.reff = kind == "wall" ? v("ri") : v("ri") * v("rj") / (v("ri") + v("rj"));
  c.mu = v("mu");
  ContactParams p;
  p.law = std::is_same_v<Normal, HertzNormal> ? Law::hertz : Law::hooke;
  p.kn = v("kn");
  p.kt = v("kt");
  p.gn = v("gn");
  p.gt = v("gt");
  p.friction = Friction::enabled;
  return contact_force<Normal, Friction>(c, p, v("dt"), shear);
}

template <class Normal, class Friction>
Errors check_case(const std::vector<Row>& rows, const std::string& law, const std::string& friction) {
  Errors e;
  for (const Row& r : rows) {
    if (r.text.at("law") != law || r.text.at("friction") != friction) continue;
    double shear[2] = {r.v.at("shear_in_x"), r.v.at("shear_in_y")};
    const ContactForce f = evaluate<Normal, Friction>(r, shear);
    const double scale = std::hypot(r.v.at("fx_i"), r.v.at("fy_i"));
    e.force = std::max(e.force, std::max(std::fabs(f.fx - r.v.at("fx_i")), std::fabs(f.fy - r.v.at("fy_i"))) / scale);
    const double tq_i = -r.v.at("ri") * f.tor, tq_j = -0.5 * f.tor;  // j: a d = 1 sphere (or the plane: unused)
    e.torque = std::max(e.torque, std::fabs(tq_i - r.v.at("tq_i")) / scale);
    if (r.text.at("kind") == "pair") e.torque = std::max(e.torque, std::fabs(tq_j - r.v.at("tq_j")) / scale);
    if (Friction::enabled) {
      const double s = std::max(std::hypot(r.v.at("shear_out_x"), r.v.at("shear_out_y")), 1e-300);
      e.shear = std::max(e.shear, std::max(std::fabs(shear[0] - r.v.at("shear_out_x")),
                                           std::fabs(shear[1] - r.v.at("shear_out_y"))) / s);
    }
    ++e.rows;
    e.sliding += r.v.at("sliding") != 0;
  }
  std::printf("%s %s: %d rows (%d sliding), worst relative difference: force %.3g, torque %.3g, history %.3g\n",
              law.c_str(), friction.c_str(), e.rows, e.sliding, e.force, e.torque, e.shear);
  return e;
}

void expect_tiers(const Errors& e, bool friction) {
  EXPECT_GE(e.rows, 140);
  if (friction) {
    EXPECT_GT(e.sliding, 20);           // the table covers the Coulomb cap ...
    EXPECT_LT(e.sliding, e.rows - 20);  // ... and sticking contacts
  }
  for (double err : {e.force, e.torque, e.shear}) {
    EXPECT_LE(err, 1e-12) << "target";
    EXPECT_LE(err, 4e-15) << "regression guard";
  }
}

}  // namespace

TEST(DemReferenceForces, HookeFrictionMatchesLammps) {
  expect_tiers(check_case<HookeNormal, CoulombHistory>(read_table(), "hooke", "friction"), true);
}
TEST(DemReferenceForces, HookeFrictionlessMatchesLammps) {
  expect_tiers(check_case<HookeNormal, Frictionless>(read_table(), "hooke", "frictionless"), false);
}
TEST(DemReferenceForces, HertzFrictionMatchesLammps) {
  expect_tiers(check_case<HertzNormal, CoulombHistory>(read_table(), "hertz", "friction"), true);
}
TEST(DemReferenceForces, HertzFrictionlessMatchesLammps) {
  expect_tiers(check_case<HertzNormal, Frictionless>(read_table(), "hertz", "frictionless"), false);
}
