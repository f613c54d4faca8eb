#pragma once
// Flags of the commands that compute statistics (`ptv stats`, `ptv analyze`),
// mapped onto ptv::pipeline::StatsOptions.
#include <optional>
#include <string>

#include "cli.hpp"
#include "ptv/pipeline/stats.hpp"

namespace ptv::cli {

/// Run metadata given on the command line (override what the input says).
struct RunFlags {
  std::string shape;
  std::optional<double> exit_width_mm, obstacle_height_mm;
  std::string frame_size_px;  ///< "W,H" px (see add_frame_size_flag)
  std::string background;     ///< PNG drawn under the quiver plot
  /// Time window, s (trajectories' time_s, inclusive); override stats.t_min_s / stats.t_max_s.
  std::optional<double> t_min_s, t_max_s;
  bool all_times = false;    ///< no default window (a DEM run's flow windows)
  bool recalibrate = false;  ///< calibration flags may contradict the input's calibration
};

/// --shape, --exit-width-mm, --obstacle-height-mm; with `all`, also
/// --frame-size-px, --t-min-s, --t-max-s, --all-times, --recalibrate,
/// --background (the ones `ptv stats` has beyond `ptv analyze`).
void add_run_flags(CLI::App& sub, RunFlags& flags, bool all = true);

/// The pipeline's options: the config loaded, the flags applied.
pipeline::StatsOptions stats_options(const std::string& tracks, const CalibrationFlags& cal, const RunFlags& run);

}  // namespace ptv::cli
