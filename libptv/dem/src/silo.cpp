#include "ptv/dem/silo.hpp"

#include <algorithm>
#include <cmath>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"

namespace ptv::dem {
namespace {
constexpr double kRowPitch = 0.86602540378443864676;  // sqrt(3)/2
}  // namespace

SiloGeometry silo_geometry(const Scene& s) {
  SiloGeometry g;
  g.x_axis = s.box_width_d / 2;
  g.y_floor_surface = 1.0;
  g.exit_half_width = 0.5 * s.exit_spheres;
  if (s.obstacle != ObstacleShape::none) {
    g.obstacle_bottom = g.y_floor_surface + s.obstacle_height_d();
    const auto c = obstacle_centres(s, g);
    double top = 0, half = 0;
    for (const auto& p : c) {
      top = std::max(top, p[1] + 0.5);
      half = std::max(half, std::fabs(p[0] - g.x_axis) + 0.5);
    }
    g.obstacle_top = top;
    g.obstacle_half_width = half;
  }
  return g;
}

std::vector<std::array<double, 2>> obstacle_centres(const Scene& s, const SiloGeometry& g) {
  std::vector<std::array<double, 2>> out;
  const double y0 = g.y_floor_surface + s.obstacle_height_d() + 0.5;  // centre of the lowest spheres
  const int n = static_cast<int>(std::lround(s.obstacle_size_d));
  switch (s.obstacle) {
    case ObstacleShape::none: break;
    case ObstacleShape::circle: {
      const double rc = 0.5 * (s.obstacle_size_d - 1.0);  // outline centres; outer diameter = size
      const int m = static_cast<int>(std::lround(2 * units::pi * rc));
      const double yc = y0 + rc;
      for (int k = 0; k < m; ++k) {
        const double a = -0.5 * units::pi + 2 * units::pi * k / m;  // first sphere at the bottom
        out.push_back({g.x_axis + rc * std::cos(a), yc + rc * std::sin(a)});
      }
      break;
    }
    case ObstacleShape::triangle:
    case ObstacleShape::inverted_triangle:
      for (int row = 0; row < n; ++row) {
        const int count = s.obstacle == ObstacleShape::triangle ? n - row : row + 1;
        for (int k = 0; k < count; ++k)
          out.push_back({g.x_axis + (k - 0.5 * (count - 1)), y0 + row * kRowPitch});
      }
      break;
    case ObstacleShape::bar:
      for (int k = 0; k < n; ++k) out.push_back({g.x_axis + (k - 0.5 * (n - 1)), y0});
      break;
  }
  return out;
}

std::int64_t hexagonal_capacity(const Scene& s) {
  const SiloGeometry g = silo_geometry(s);
  const auto obs = obstacle_centres(s, g);
  std::int64_t count = 0;
  for (int row = 0;; ++row) {
    const double y = g.y_floor_surface + 0.5 + row * kRowPitch;
    if (y > g.y_floor_surface + s.box_height_d - 0.5) break;
    for (double x = 0.5 + 0.5 * (row % 2); x <= s.box_width_d - 0.5 + 1e-9; x += 1.0) {
      bool free = true;
      for (const auto& c : obs)
        if (std::hypot(x - c[0], y - c[1]) < 1.0 - 1e-9) { free = false; break; }
      count += free;
    }
  }
  return count;
}

World build_silo(const Scene& s, std::mt19937_64& rng) {
  const SiloGeometry g = silo_geometry(s);
  World w;
  w.walls.enabled = true;
  w.walls.x_left = 0;
  w.walls.x_right = s.box_width_d;
  // Floor: unit spheres centred on y = 0.5. With an even number of exit
  // spheres the axis falls between two spheres, with an odd number on one.
  const double offset = (s.exit_spheres % 2 == 0) ? 0.5 : 0.0;
  const int kmax = static_cast<int>(std::floor(g.x_axis - 0.5 - offset + 1e-9));
  for (int k = -kmax - (offset > 0 ? 1 : 0); k <= kmax; ++k) {
    const double x = g.x_axis + offset + k;
    if (x < 0.5 - 1e-9 || x > s.box_width_d - 0.5 + 1e-9) continue;
    const bool in_exit = std::fabs(x - g.x_axis) < g.exit_half_width;
    w.fixed.add(x, 0.5, 0.5, in_exit ? FixedSpheres::plug : FixedSpheres::floor);
  }
  for (const auto& c : obstacle_centres(s, g)) w.fixed.add(c[0], c[1], 0.5, FixedSpheres::obstacle);

  // Square lattice, jittered: above the obstacle (pour), or from just above
  // the floor with the sites the obstacle covers left empty (lattice).
  const double a = s.lattice_spacing_d, jit = s.jitter_d;
  std::uniform_real_distribution<double> u(-jit, jit);
  const bool from_floor = s.fill_method == FillMethod::lattice;
  const double y_start = from_floor ? g.y_floor_surface + 0.5 + (a - 1.0)
                                    : std::max(g.y_floor_surface, g.obstacle_top) + 0.5 + a;
  const int per_row = static_cast<int>(std::floor((s.box_width_d - 1.0 - 2 * jit) / a)) + 1;
  const double x_first = 0.5 * (s.box_width_d - (per_row - 1) * a);
  const auto obstacle = from_floor ? obstacle_centres(s, g) : std::vector<std::array<double, 2>>{};
  // A jittered grain moves by < sqrt(2) jit: clear of the obstacle's unit spheres by a - 1.
  const double clearance = 1.0 + std::max(a - 1.0, 2 * jit);
  auto free_site = [&](double x, double y) {
    for (const auto& c : obstacle)
      if (std::hypot(x - c[0], y - c[1]) < clearance) return false;
    return true;
  };
  for (std::int64_t site = 0, i = 0; i < s.n_grains; ++site) {
    const double x = x_first + static_cast<double>(site % per_row) * a;
    const double y = y_start + static_cast<double>(site / per_row) * a;
    if (!free_site(x, y)) continue;
    const double xj = x + u(rng), yj = y + u(rng);
    w.grains.add(xj, yj, 0.5, unit_density, i++);
  }
  return w;
}

}  // namespace ptv::dem
