#pragma once
// Tracks -> region A statistics, field and figures; shared by `ptv stats` and
// `ptv analyze` (defined in cmd_stats.cpp).
#include <filesystem>
#include <optional>
#include <string>

#include "cli.hpp"

namespace ptv::cli {

/// Run metadata given on the command line (override what the input says).
struct RunFlags {
  std::string shape;
  std::optional<double> exit_width_mm, obstacle_height_mm;
  std::string frame_size;   ///< "W,H" px, resolves a default exit for tracks.csv
  std::string background;   ///< PNG drawn under the quiver plot
  /// Time window, s (trajectories' time_s, inclusive); override stats.t_min_s / stats.t_max_s.
  std::optional<double> t_min_s, t_max_s;
};

/// Keeps only the points inside the time window (flags, else config) before
/// velocities are formed; the window is echoed in stats.json "time_window_s".
/// Writes OUTDIR (stats.json, stats.h5, figures) as a whole or not at all.
void run_stats(const std::filesystem::path& tracks_path, const CalibrationFlags& cal, const RunFlags& runflags,
               const std::filesystem::path& outdir, bool overwrite, bool quiet);

}  // namespace ptv::cli
