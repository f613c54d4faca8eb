#pragma once
// Tracks (tracks.h5, tracks.csv, a trackpy CSV, trajectories.h5) -> region A
// statistics, the velocity field and figures: the job `ptv stats`, `ptv
// analyze` and the Python module share. Two steps: load_tracks (file ->
// physical trajectories, saying what it assumed) and compute_stats (in-memory
// trajectories -> results).
//
// Calibration of the input, in this order:
//   tracks.h5 / trajectories.h5: the calibration stored in /parameters;
//   tracks.csv: the calibration in run.json beside it (as `ptv track` writes
//     it), and its time_s, x_mm, y_mm columns when present (used as they are);
//     otherwise the config and the flags (the exit from --exit-px, cell.exit_px
//     or the bottom centre of --frame-size-px).
// A flag that contradicts what the input says is refused unless `recalibrate`
// is set; then positions are recomputed from the pixel columns with the flags.
// The config's calibration keys never override what the input says.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/analysis/field.hpp"
#include "ptv/analysis/figures.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/time_window.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::pipeline {

/// Run metadata and selections given by the caller (flags); each overrides what
/// the input and the config say.
struct StatsOverrides {
  std::string shape;                                        ///< obstacle shape
  std::optional<double> exit_width_mm, obstacle_height_mm;  ///< W, L, mm
  /// W,H px of the frames the pixel columns of a tracks.csv refer to; its
  /// bottom centre is the default exit (as for `ptv calib` and `ptv render`).
  std::optional<std::array<int, 2>> frame_size_px;
  std::optional<double> t_min_s, t_max_s;                   ///< time window, s (inclusive)
  /// Every point, even where the input has a default window (a DEM run's flow windows).
  bool all_times = false;
  std::filesystem::path background_png;                    ///< drawn under the quiver plot (empty: none)
};

struct StatsOptions {
  std::filesystem::path tracks;             ///< tracks.h5 / trajectories.h5 / tracks.csv
  Config config;                            ///< [stats] and, for a CSV without stored calibration, the calibration
  std::string config_path;                  ///< for messages ("" when none)
  calib::CalibrationOverrides calibration;  ///< flags: a CSV's calibration, or a recalibration (`recalibrate`)
  bool recalibrate = false;                 ///< flags may contradict the stored calibration
  StatsOverrides run;
};

/// Physical trajectories read from a file, and what was assumed to get them.
struct LoadedTracks {
  Trajectories trajectories;
  calib::Calibration calibration;
  std::array<int, 2> frame_size_px{0, 0};  ///< 0,0 when unknown
  std::string calibration_source;          ///< "stored in tracks.h5", "run.json beside tracks.csv", ...
  std::vector<std::string> assumptions;    ///< one sentence each, for stderr and stats.json
  /// The window the input asks for when none is given: a DEM run's flow
  /// windows (trajectories.h5 /parameters/dem/flow_windows_s), as its summary.json uses.
  std::optional<analysis::TimeWindow> default_window;
  analysis::CellOutline outline;  ///< walls, floor, obstacle (trajectories.h5 /parameters/geometry_mm)
};

struct StatsResult {
  Trajectories trajectories;  ///< after the time window
  calib::Calibration calibration;
  std::array<int, 2> frame_size_px{0, 0};  ///< 0,0 when unknown
  analysis::StatsParams params;
  analysis::TimeWindow window;
  analysis::RegionStats stats;
  analysis::VelocityField field;
  analysis::CellOutline outline;
  std::vector<std::string> assumptions;
  nlohmann::json json;  ///< the content of stats.json
};

/// Reads the tracks and makes them physical (calibration rules above).
/// InputError / ConfigError name the file, the field and the value.
LoadedTracks load_tracks(const StatsOptions& o);

/// Applies the run overrides and the time window (before velocities are
/// formed; flags, else the config, else the input's default window), computes
/// region A statistics and the field.
StatsResult compute_stats(LoadedTracks tracks, const StatsOptions& o);
/// load_tracks then compute_stats.
StatsResult compute_stats(const StatsOptions& o);

/// stats.json, stats.h5 and the figures, into `out` (staged).
void write_stats_outputs(const StatsResult& r, const StatsOptions& o, const OutputDir& out);

/// A few human-readable lines: calibration, region, window, the observables, warnings.
std::string describe_stats(const StatsResult& r);

}  // namespace ptv::pipeline
