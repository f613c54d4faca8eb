#pragma once
// Tracks (tracks.h5, tracks.csv, a trackpy CSV, trajectories.h5) -> region A
// statistics, the velocity field and figures: the job `ptv stats`, `ptv
// analyze` and the Python module share. Two steps: the load step (file ->
// physical trajectories, saying what it assumed: load_stats_input, or
// calibrate_pixel_tracks / physical_stats_input for tables in memory) and
// compute_stats (StatsInput -> results).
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

/// What the statistics start from: physical trajectories, the calibration
/// behind them and what was assumed to get them. The load step makes it (from
/// a file, or from tracks in memory); the compute step takes it.
struct StatsInput {
  Trajectories trajectories;
  calib::Calibration calibration;
  std::array<int, 2> frame_size_px{0, 0};  ///< px; 0,0 when unknown
  std::string calibration_source;          ///< "stored in tracks.h5", "run.json beside tracks.csv", ...
  std::vector<std::string> assumptions;    ///< one sentence each, for stderr and stats.json
  /// The window the input asks for when none is given: a DEM run's flow
  /// windows (trajectories.h5 /parameters/dem/flow_windows_s), as its summary.json uses.
  std::optional<analysis::TimeWindow> default_window;
  CellOutline outline;  ///< walls, floor, obstacle (trajectories.h5 /parameters/geometry_mm)
};

struct StatsResult {
  Trajectories trajectories;  ///< after the time window
  calib::Calibration calibration;
  std::array<int, 2> frame_size_px{0, 0};  ///< 0,0 when unknown
  analysis::StatsParams params;
  analysis::TimeWindow window;
  analysis::RegionStats stats;
  analysis::VelocityField field;
  CellOutline outline;
  std::vector<std::string> assumptions;
  nlohmann::json json;  ///< the content of stats.json
};

/// Load step: reads o.tracks (tracks.h5, trajectories.h5, tracks.csv, a
/// trackpy CSV) and makes it physical (calibration rules above).
/// InputError / ConfigError name the file, the field and the value.
StatsInput load_stats_input(const StatsOptions& o);

/// Load step for pixel tracks in memory (a tracks.csv read, a DataFrame): the
/// calibration `stored` (JSON as in tracks.h5 /parameters/calibration;
/// nullptr: the config's) with o.calibration on top (a flag contradicting
/// `stored` is refused unless o.recalibrate); the frame size from `stored`,
/// else o.run.frame_size_px. Without `has_radius` (trackpy: no r column)
/// every disk gets the calibration's bead radius. ConfigError naming `where`
/// when neither an exit position nor a frame size is known.
StatsInput calibrate_pixel_tracks(PixelTracks pixels, const nlohmann::json* stored, RunInfo info,
                                  const StatsOptions& o, const std::string& where, bool has_radius = true);

/// A DEM run's flow windows from its stored /parameters (dem.flow_windows_s,
/// [[t0_s, t1_s], ...]): the window `ptv stats` uses by default, as the run's
/// summary.json does. None when the parameters have none; InputError (prefixed
/// by `where`) when they are malformed.
std::optional<analysis::TimeWindow> dem_flow_windows(const nlohmann::json& parameters, const std::string& where);

/// Load step for physical trajectories in memory (a trajectories table, a
/// DataFrame in mm): the calibration `stored` (nullptr: the config's) gives
/// the bead diameter and, when t.frame_interval_s is 0, the interval 1/fps.
/// Flags that agree with `stored` are accepted, --diameter-mm with
/// o.recalibrate too; any other is an InputError (no pixels to recalibrate).
StatsInput physical_stats_input(Trajectories t, const nlohmann::json* stored, const StatsOptions& o,
                                const std::string& where);

/// Compute step: applies the run overrides and the time window (before
/// velocities are formed; flags, else the config, else the input's default
/// window), computes region A statistics and the field of the trajectories in
/// `in`. o.tracks names the source in stats.json and messages (it is not read).
StatsResult compute_stats(StatsInput in, const StatsOptions& o);
/// load_stats_input, then compute_stats.
StatsResult compute_stats(const StatsOptions& o);

/// stats.json, stats.h5 and the figures, into `out` (staged).
void write_stats_outputs(const StatsResult& r, const StatsOptions& o, const OutputDir& out);

/// A few human-readable lines: calibration, region, window, the observables, warnings.
std::string describe_stats(const StatsResult& r);

}  // namespace ptv::pipeline
