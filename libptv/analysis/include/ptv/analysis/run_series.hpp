#pragma once
// Series over runs (the paper's Tgx(L), phi(L) and phi-vs-Tgx figures): one
// row per run from its stats.json, grouped by obstacle shape; runs without an
// obstacle (shape "none" or L absent) give the no-obstacle level.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::analysis {

struct SeriesRun {
  std::string name;  ///< run folder name
  RunInfo run;
  RegionStats observables;  ///< the rows of observables.hpp read from its stats.json (the rest left empty)
  std::int64_t n_samples = 0, n_frames = 0;
  /// No obstacle: shape "none" or L absent.
  bool no_obstacle() const { return run.obstacle_shape == "none" || !run.obstacle_height_mm; }
};

/// Reads one run from a stats.json object (as written by stats_json);
/// InputError names `where` and the field.
SeriesRun series_run_from_json(const nlohmann::json& stats, const std::string& name, const std::string& where);

/// series.csv: name,shape,W_mm,L_mm, then each observable (observables.hpp)
/// and its standard error (phi,phi_stderr,tgx_mm2_s2,tgx_stderr_mm2_s2,
/// tgy_mm2_s2,tgy_stderr_mm2_s2,psi6_abs,psi6_abs_stderr,mean_vx_mm_s,mean_vy_mm_s), then
/// n_samples,n_frames; rows sorted by shape, W, L; absent values are empty cells.
std::string series_csv(std::vector<SeriesRun> runs);

/// Mean of a quantity over the no-obstacle runs that have it (absent if none).
std::optional<double> no_obstacle_level(const std::vector<SeriesRun>& runs, bool tgx);


}  // namespace ptv::analysis
