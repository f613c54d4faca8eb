#pragma once
// Velocity field on a grid (the paper's velocity-field figure): per cell the
// mean vx, vy, the sample count, the local Tgx (and Tgy) and the local phi.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/velocity.hpp"
#include "ptv/core/geometry.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::analysis {

/// Row-major grids [iy * nx + ix]; cell (ix, iy) covers
/// [x0 + ix bin, x0 + (ix+1) bin] x [y0 + iy bin, y0 + (iy+1) bin] (mm, y down:
/// iy = 0 is the highest row in the silo). Cells without the samples a value
/// needs hold NaN (count says why); NaN is the documented missing marker.
struct VelocityField {
  double x0_mm = 0, y0_mm = 0, bin_mm = 0;
  std::size_t nx = 0, ny = 0;
  std::int64_t n_frames = 0;
  std::vector<std::int64_t> count;     ///< velocity samples per cell, all frames
  std::vector<double> mean_vx_mm_s;    ///< NaN when count = 0
  std::vector<double> mean_vy_mm_s;    ///< NaN when count = 0
  std::vector<double> tgx_mm2_s2;      ///< local <(vx - <vx>_cell)^2>; NaN when count < 2
  std::vector<double> tgy_mm2_s2;      ///< NaN when count < 2
  std::vector<double> phi;             ///< exact disk area in the cell / cell area, mean over frames
  Rect extent_mm() const;
  double x_center(std::size_t ix) const { return x0_mm + (static_cast<double>(ix) + 0.5) * bin_mm; }
  double y_center(std::size_t iy) const { return y0_mm + (static_cast<double>(iy) + 0.5) * bin_mm; }
};

/// Grid: p.field_extent_mm or the extent of all disk centres, with edges on
/// multiples of the bin from 0 (x = 0 and y = 0 are cell edges); bin
/// p.field_bin_mm or one disk diameter. A sample belongs to the cell holding
/// its position.
VelocityField velocity_field(const Trajectories& t, const std::vector<VelocitySample>& samples,
                             const StatsParams& p);
VelocityField velocity_field(const Trajectories& t, const StatsParams& p);

/// The bin the field uses for `t` under `p` (mm).
double field_bin_mm(const Trajectories& t, const StatsParams& p);

}  // namespace ptv::analysis
