#pragma once
// Statistics as named numeric arrays (path, values, shape, unit), for a
// results file such as stats.h5 (written by ptv::io, which owns HDF5).
#include <cstddef>
#include <string>
#include <vector>

#include "ptv/analysis/field.hpp"
#include "ptv/analysis/region_stats.hpp"

namespace ptv::analysis {

struct NamedArray {
  std::string path;               ///< e.g. "observables/tgx_mm2_s2"
  std::vector<double> values;     ///< row-major
  std::vector<std::size_t> shape; ///< {} for a scalar
  std::string unit;               ///< H5MD units notation: "mm+2 s-2", "mm s-1", "mm", "s mm-1", "1"
};

/// /observables of stats.h5: the observables of observables.hpp under their
/// keys and units (absent values are left out; stats.json says null and why),
/// n_samples, n_frames, region_mm/{x0,x1,y0,y1}, pdf_vx and
/// pdf_vy/{edges_mm_s, density, density_stderr, counts}, phi_per_frame and frames.
std::vector<NamedArray> region_arrays(const RegionStats& s);

/// observables/field/...: x_edges_mm, y_edges_mm, count, mean_vx_mm_s,
/// mean_vy_mm_s, tgx_mm2_s2, tgy_mm2_s2, phi, each of shape {ny, nx}
/// (NaN where a cell has no data, see VelocityField).
std::vector<NamedArray> field_arrays(const VelocityField& f);

}  // namespace ptv::analysis
