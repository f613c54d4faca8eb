#pragma once
// Time window of the statistics: keep only the trajectory points with
// t_min_s <= time_s <= t_max_s (trajectories' time_s, s), BEFORE velocities
// are formed. Velocities are then differences of points inside the window
// only, so nothing outside it (a fill, a clog, a kick just before t_min_s)
// leaks into a sample; the cost is that the first and last frame of the
// window carry no central-difference velocity. Filtering the velocity samples
// of the whole file instead would let the edge samples straddle the window.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/config.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::analysis {

struct TimeWindow {
  std::optional<double> t_min_s;  ///< s, inclusive; absent: no lower bound
  std::optional<double> t_max_s;  ///< s, inclusive; absent: no upper bound
  /// Besides the bounds, only points inside one of these [t0, t1] intervals
  /// (s, inclusive): a DEM run's flow windows. Empty: no such restriction.
  /// Tracks are cut at the gaps between intervals (the steps across them are
  /// longer than max_gap_frames), so no velocity spans a gap.
  std::vector<std::array<double, 2>> intervals_s;
  std::string source;  ///< where it comes from ("flags", "config FILE", ...), echoed
  bool active() const { return t_min_s.has_value() || t_max_s.has_value() || !intervals_s.empty(); }
  bool contains(double time_s) const {
    if ((t_min_s && time_s < *t_min_s) || (t_max_s && time_s > *t_max_s)) return false;
    if (intervals_s.empty()) return true;
    for (const auto& i : intervals_s)
      if (time_s >= i[0] && time_s <= i[1]) return true;
    return false;
  }
  /// Throws ConfigError naming `min_name` / `max_name` (e.g. "--t-min-s") on a
  /// non-finite bound or t_min_s >= t_max_s.
  void validate(const std::string& min_name, const std::string& max_name) const;
};

/// stats.t_min_s and stats.t_max_s of a config (s; absent keys: no bound).
/// Validated; errors name the config file and key.
TimeWindow time_window_params(const Config& config);

/// The points of `t` inside `w` (instantaneous-velocity columns kept aligned;
/// frame interval and run info copied). Throws InputError, prefixed by
/// `where`, when no point is left, naming the window and the table's time range.
Trajectories select_time_window(const Trajectories& t, const TimeWindow& w, const std::string& where);

/// Echo for stats.json: {"t_min_s", "t_max_s" (null when absent), "intervals_s"
/// ([[t0, t1], ...], empty when none), "source", "points_kept", "points_total",
/// "frames_kept", "frames_total", "velocities"}.
nlohmann::json time_window_json(const TimeWindow& w, const Trajectories& all, const Trajectories& kept);

}  // namespace ptv::analysis
