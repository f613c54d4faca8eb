#pragma once
// The state of a DEM system as plain structure-of-arrays tables.
//
// Units: d = m = g = 1. The DEM's y axis points UP (gravity along -y); the
// physical (mm, y down) frame is produced only by the recorder (recorder.hpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ptv/core/units.hpp"

namespace ptv::dem {

/// Mobile grains: disks in the plane with the mass and inertia of spheres.
struct Grains {
  std::vector<double> x, y;            ///< centre, d
  std::vector<double> vx, vy;          ///< velocity, sqrt(g d)
  std::vector<double> omega;           ///< angular velocity about z, sqrt(g/d) (empty without friction)
  std::vector<double> fx, fy;          ///< force, m g
  std::vector<double> torque;          ///< torque about z, m g d (empty without friction)
  std::vector<double> radius;          ///< d
  std::vector<double> mass;            ///< m
  std::vector<std::int64_t> id;        ///< stable id, >= 0 (kept when grains are removed)

  std::size_t size() const { return x.size(); }
  /// Adds a grain at rest; mass = density * 4/3 pi r^3 (density 6/pi gives m = 1 for d = 1).
  void add(double x0, double y0, double r, double density, std::int64_t grain_id);
};

/// Density (m / d^3) that gives a d = 1 sphere the mass 1.
inline constexpr double unit_density = 6.0 / units::pi;

/// Immobile spheres (floor, obstacle, exit plug). Inactive ones are ignored.
struct FixedSpheres {
  enum Kind : std::uint8_t { floor = 0, obstacle = 1, plug = 2 };
  std::vector<double> x, y, radius;  ///< d
  std::vector<std::uint8_t> kind;
  std::vector<std::uint8_t> active;
  std::size_t size() const { return x.size(); }
  void add(double x0, double y0, double r, Kind k) {
    x.push_back(x0); y.push_back(y0); radius.push_back(r); kind.push_back(k); active.push_back(1);
  }
};

/// Flat vertical side walls: grains live in x_left < x < x_right.
struct Walls {
  bool enabled = true;
  double x_left = 0, x_right = 34;  ///< d
};

struct World {
  Grains grains;
  FixedSpheres fixed;
  Walls walls;
  double gravity = 1.0;  ///< g along -y, in units of g (0 for free collisions)
  double time = 0;       ///< sqrt(d/g)
  std::int64_t step = 0;
};

}  // namespace ptv::dem

#include <iosfwd>
namespace ptv::dem {
/// Binary state of the world (checkpoints). load_world throws InputError on a truncated file.
void save_world(std::ostream& out, const World& world);
void load_world(std::istream& in, World& world);
}  // namespace ptv::dem
