#pragma once
// Tracks (tracks.h5, tracks.csv, trajectories.h5) -> region A statistics, the
// velocity field and figures: the job `ptv stats`, `ptv analyze` and the Python
// module share.
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "ptv/analysis/field.hpp"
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
  std::optional<std::array<int, 2>> frame_size_px;          ///< W,H px: default exit for a tracks.csv
  std::optional<double> t_min_s, t_max_s;                   ///< time window, s (inclusive)
  std::filesystem::path background_png;                    ///< drawn under the quiver plot (empty: none)
};

struct StatsOptions {
  std::filesystem::path tracks;             ///< tracks.h5 / trajectories.h5 / tracks.csv
  Config config;                            ///< [stats] and, for a CSV, the calibration
  std::string config_path;                  ///< for messages ("" when none)
  calib::CalibrationOverrides calibration;  ///< flags: recalibrate an .h5 with pixels, or calibrate a CSV
  StatsOverrides run;
};

struct StatsResult {
  Trajectories trajectories;  ///< after the time window
  calib::Calibration calibration;
  std::array<int, 2> frame_size_px{0, 0};  ///< 0,0 when unknown
  analysis::StatsParams params;
  analysis::TimeWindow window;
  analysis::RegionStats stats;
  analysis::VelocityField field;
  nlohmann::json json;  ///< the content of stats.json
};

/// What the statistics start from: physical trajectories and the calibration
/// behind them. The load step makes it (from a file, or from pixel tracks in
/// memory); the compute step takes it.
struct StatsInput {
  Trajectories trajectories;
  calib::Calibration calibration;
  std::array<int, 2> frame_size_px{0, 0};  ///< px; 0,0 when unknown
  std::string calibration_source;          ///< echoed in stats.json ("stored in tracks.h5", ...)
};

/// Load step: reads o.tracks (tracks.h5, trajectories.h5 or tracks.csv) and
/// calibrates it (the file's calibration, or for a CSV the config's, with
/// o.calibration on top).
StatsInput load_stats_input(const StatsOptions& o);

/// Load step for pixel tracks in memory (a tracks.csv read, a DataFrame):
/// the calibration `stored` (JSON as in tracks.h5 /parameters/calibration;
/// nullptr: the config's) with o.calibration on top; the frame size from
/// `stored`, else o.run.frame_size_px. ConfigError naming `where` when neither
/// an exit position nor a frame size is known.
StatsInput calibrate_pixel_tracks(const PixelTracks& pixels, const nlohmann::json* stored, RunInfo info,
                                  const StatsOptions& o, const std::string& where);

/// Load step for physical trajectories in memory (a trajectories table, a
/// DataFrame in mm): the calibration `stored` (nullptr: the config's) gives
/// the bead diameter and, when t.frame_interval_s is 0, the interval 1/fps.
/// InputError when o.calibration has flags (nothing to recalibrate).
StatsInput physical_stats_input(Trajectories t, const nlohmann::json* stored, const StatsOptions& o,
                                const std::string& where);

/// Compute step: applies the run overrides and the time window (before
/// velocities are formed), computes region A statistics and the field of the
/// trajectories in `in`. o.tracks names the source in stats.json and messages
/// (it is not read).
StatsResult compute_stats(StatsInput in, const StatsOptions& o);

/// load_stats_input, then compute_stats.
StatsResult compute_stats(const StatsOptions& o);

/// stats.json, stats.h5 and the figures, into `out` (staged).
void write_stats_outputs(const StatsResult& r, const StatsOptions& o, const OutputDir& out);

/// A few human-readable lines: calibration, region, window, phi, Tgx, Tgy, warnings.
std::string describe_stats(const StatsResult& r);

}  // namespace ptv::pipeline
