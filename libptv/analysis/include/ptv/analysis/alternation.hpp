#pragma once
// Alternate flow past the obstacle (the paper saw it with the circle and the
// triangle and left it to future work): which side of the obstacle the grains
// pass on, as a time series, its switching events and the times between them.
//
// A grain passes the obstacle when its track crosses the horizontal line
// y = line_y_mm (default -L, the obstacle's lowest point; y down, so moving
// down is y increasing) between two consecutive samples at most
// max_gap_frames apart; the crossing time and x are interpolated linearly.
// Left: x < 0 at the crossing; right: x >= 0. In bins of bin_s the left share
// is n_left / (n_left + n_right) (undefined for an empty bin). The flow is on
// the left while the share is above 1/2 + hysteresis, on the right below
// 1/2 - hysteresis, unchanged in between; a switch is a change of side, at the
// centre of the bin that makes it. Dwell times: between consecutive switches
// (the first and last partial dwell are not counted).
//
// Counting noise alone makes switches: with 25 crossings in a bin a 50/50
// flow has a share sd of 0.1. So the switches are set against a null model
// in which every crossing, at its own time, goes left with the run's overall
// left share independently (binomial per bin, same rule): the mean and sd of
// its switch count over kNullReplicas replicas (fixed seed: deterministic),
// and z = (observed - null mean) / null sd. Only a z well above 2 says the
// flow alternates more than chance.
//
// Input: ptv::Trajectories only (mm, s): the same code for footage and DEM.
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/tables.hpp"

namespace ptv::analysis {

inline constexpr int kNullReplicas = 400;

struct AlternationParams {
  double line_y_mm = -30;       ///< mm (y down): the obstacle's lowest point, -L
  double bin_s = 0.1;           ///< s
  double hysteresis = 0.1;      ///< share thresholds 1/2 +- this, in (0, 1/2)
  double max_gap_frames = 3.0;  ///< as the velocities' (velocity.hpp)
  void validate() const;        ///< ConfigError naming the stats.alternation_* key
};

struct Alternation {
  AlternationParams params;
  std::int64_t n_left = 0, n_right = 0;      ///< crossings
  std::vector<double> bin_start_s;           ///< start of each bin, s
  std::vector<std::int64_t> left, right;     ///< crossings per bin
  std::vector<double> share_left;            ///< per bin; NaN when the bin is empty
  std::vector<double> switch_times_s;        ///< s
  std::vector<int> switch_to_left;           ///< 1: the flow went to the left at that switch
  std::vector<double> dwell_s;               ///< between consecutive switches, s
  std::optional<double> dwell_mean_s, dwell_stderr_s;  ///< stderr = sd / sqrt(n), n >= 2
  /// Switches of the null model (no alternation, counting noise only): mean, sd, z of the observed count.
  std::optional<double> null_switches_mean, null_switches_sd, switches_z;
};

/// The crossings of `t` and their time series; empty (no bins) without crossings.
Alternation alternation(const Trajectories& t, const AlternationParams& p);

nlohmann::json to_json(const Alternation& a);

}  // namespace ptv::analysis
