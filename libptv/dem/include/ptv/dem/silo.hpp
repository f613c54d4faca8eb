#pragma once
// The paper's silo built from a scene: floor of fixed spheres with the exit
// made by removing spheres, obstacles of fixed spheres, flat side walls.
//
// DEM frame (d, y up): the side walls are x = 0 and x = box_width, the axis is
// x = box_width / 2, the floor spheres' centres are at y = 0.5, so the floor
// surface (the top of the floor spheres, origin of the physical frame) is y = 1.
#include <array>
#include <random>
#include <vector>

#include "ptv/dem/scene.hpp"
#include "ptv/dem/world.hpp"

namespace ptv::dem {

struct SiloGeometry {
  double x_axis = 17;          ///< d
  double y_floor_surface = 1;  ///< d
  double exit_half_width = 2;  ///< d, half the gap between the exit's edge spheres
  double obstacle_bottom = 0;  ///< d (lowest point), 0 without obstacle
  double obstacle_top = 0;     ///< d (highest point)
  double obstacle_half_width = 0;
};

SiloGeometry silo_geometry(const Scene& scene);

/// Centres (d) of the fixed spheres of the obstacle, lowest point at
/// y_floor_surface + L. Circle: ring of round(pi (size-1)) spheres; triangle:
/// filled rows n, n-1, ..., 1 (n = round(size)); inverted: 1, 2, ..., n;
/// bar: n touching spheres.
std::vector<std::array<double, 2>> obstacle_centres(const Scene& scene, const SiloGeometry& g);

/// Sites of a hexagonal (triangular-lattice) packing of unit disks in the box
/// above the floor and below box_height, not overlapping the obstacle.
std::int64_t hexagonal_capacity(const Scene& scene);

/// Floor (kind floor), exit plug (kind plug, active: the exit starts closed),
/// obstacle, walls, and the grains on a jittered square lattice of pitch
/// fill.lattice_spacing: above the obstacle (fill.method pour), or from a gap
/// of (pitch - 1) d above the floor, sites within 1 + max(pitch - 1, 2 jitter) d
/// of an obstacle sphere left empty (lattice). Sites above the box top are
/// allowed: those grains fall in.
World build_silo(const Scene& scene, std::mt19937_64& rng);

}  // namespace ptv::dem
