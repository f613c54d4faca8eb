#pragma once
// Bond-orientational order psi6 of each grain in one frame (the paper's
// "crystalline order" above the exit, measured).
//
//   psi6_j = (1/6) sum_{k in N_j} exp(6 i theta_jk)
//
// N_j: the (at most 6) nearest other grains with |r_k - r_j| <= 1.2 d_jk,
// d_jk the nominal diameter (or r_j + r_k with measured radii); theta_jk the
// angle of r_k - r_j from the x axis. Dividing by 6, not by |N_j|, counts a
// missing neighbour as disorder: a grain with one neighbour is not
// "perfectly ordered" in a dilute flow. |psi6| = 1 inside a triangular
// lattice, 0 on a square lattice (4 neighbours at 90 degrees). |psi6| does not
// depend on the y direction (y down flips theta, i.e. conjugates psi6).
//
// Input: one frame's points (mm, any frame of reference); the same code for
// footage and DEM (it only sees ptv::TrajectoryPoint).
#include <complex>
#include <cstddef>
#include <optional>
#include <vector>

#include "ptv/core/geometry.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::analysis {

inline constexpr double kPsi6CutoffFactor = 1.2;  ///< neighbours within 1.2 d
inline constexpr int kPsi6MaxNeighbours = 6;

struct GrainOrder {
  std::size_t index = 0;    ///< into the frame's points
  std::complex<double> psi6;
  int n_neighbours = 0;     ///< |N_j|, 0..6
};

/// psi6 of every point of `frame_points` whose centre lies in `region`;
/// neighbours are searched among all points of the frame (inside or outside
/// the region). Nominal diameter `disk_diameter_mm`, else each r_mm (> 0).
std::vector<GrainOrder> psi6_in_region(const std::vector<TrajectoryPoint>& frame_points, const Rect& region,
                                       std::optional<double> disk_diameter_mm);

}  // namespace ptv::analysis
