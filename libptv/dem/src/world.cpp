#include "ptv/dem/world.hpp"

#include <istream>
#include <ostream>

#include "ptv/core/units.hpp"
#include "serialize.hpp"

namespace ptv::dem {

void Grains::add(double x0, double y0, double r, double density, std::int64_t grain_id) {
  x.push_back(x0); y.push_back(y0);
  vx.push_back(0); vy.push_back(0);
  fx.push_back(0); fy.push_back(0);
  if (!omega.empty() || !torque.empty()) { omega.push_back(0); torque.push_back(0); }
  radius.push_back(r);
  mass.push_back(density * 4.0 / 3.0 * units::pi * r * r * r);
  id.push_back(grain_id);
}

void save_world(std::ostream& o, const World& w) {
  const auto& g = w.grains;
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius, &g.mass})
    write_vec(o, *v);
  write_vec(o, g.id);
  const auto& f = w.fixed;
  write_vec(o, f.x); write_vec(o, f.y); write_vec(o, f.radius); write_vec(o, f.kind); write_vec(o, f.active);
  write_pod(o, static_cast<std::uint8_t>(w.walls.enabled));
  write_pod(o, w.walls.x_left); write_pod(o, w.walls.x_right);
  write_pod(o, w.gravity); write_pod(o, w.time); write_pod(o, w.step);
}

void load_world(std::istream& in, World& w) {
  auto& g = w.grains;
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius, &g.mass})
    read_vec(in, *v);
  read_vec(in, g.id);
  auto& f = w.fixed;
  read_vec(in, f.x); read_vec(in, f.y); read_vec(in, f.radius); read_vec(in, f.kind); read_vec(in, f.active);
  w.walls.enabled = read_pod<std::uint8_t>(in) != 0;
  w.walls.x_left = read_pod<double>(in); w.walls.x_right = read_pod<double>(in);
  w.gravity = read_pod<double>(in); w.time = read_pod<double>(in); w.step = read_pod<std::int64_t>(in);
}

}  // namespace ptv::dem
