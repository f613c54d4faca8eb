#pragma once
// What accuracy costs in time (`ptv tradeoff`): footage with known truth is
// rendered here (libptv/synth: a flowing dense packing, back-lit and
// front-lit) or given, each detection mode runs the detect+link chain on it,
// and each is scored against the truth and timed (CPU and wall, this machine,
// this run); then the linker alone, with prediction and memory on and off, at
// the footage's frame rate and a half and a third of it. Times are compared as
// ratios to `balanced` in the same run.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/output_dir.hpp"

namespace ptv::pipeline {

struct TradeoffOptions {
  int width_px = 832, height_px = 880;  ///< rendered frame size
  int n_frames = 10;                    ///< frames per appearance
  double r_px = 12.2;                   ///< disk radius (the default calibration's 6.35 mm at 0.26 mm/px)
  double phi = 0.80;                    ///< area fraction of the packing
  double max_speed_px_per_frame = 2.0;  ///< flow speed near the exit
  double noise_sigma = 0.01;            ///< additive noise, intensity units [0, 1]
  std::uint64_t seed = 1;
  bool quiet = false;                   ///< no progress on stderr
  /// Given footage instead of rendered (`--footage DIR --truth CSV`): any
  /// frame source open_frames reads, and its true positions (a tracks CSV:
  /// frame, particle, x, y px; the frame numbers of the source). Both or
  /// neither; the rendered-scene fields above are then unused but n_frames
  /// (at most this many frames are measured).
  std::filesystem::path footage, truth;
  /// --quick: 320 x 320 px, 4 frames (seconds, for the test suite).
  static TradeoffOptions quick();
};

/// One setting on one footage: accuracy against the truth and its cost.
/// Stage "detection": a mode's detect+link per frame. Stage "linking": the
/// linker alone (prediction and memory on or off) on `balanced`'s detections
/// of the same footage, every frame or every 2nd / 3rd (a slower camera: larger
/// displacements); the detection fields are then NaN (null in JSON, empty in CSV).
struct TradeoffRow {
  std::string stage = "detection";  ///< what is varied: detection | linking
  std::string appearance;           ///< back-lit | front-lit | the given footage's file name
  std::string setting;              ///< fast | balanced | accurate | hough-only (method none, one pass: the baseline of Hough alone)
  int frames = 0;
  double particles_per_frame = 0;   ///< true particles in view (mean)
  double cpu_ms_per_frame = 0;      ///< process CPU time (all threads) in detect+link, per frame
  double wall_ms_per_frame = 0;     ///< wall time in detect+link, per frame
  double first_frame_wall_ms = 0;   ///< the first frame alone (accurate learns the appearance there)
  double frames_per_s = 0;          ///< 1000 / wall_ms_per_frame
  double recall = 0, precision = 0;
  double rmse_px = 0;               ///< centre RMSE over matches, px
  double bias_x_px = 0, bias_y_px = 0;
  double cpu_time_vs_balanced = 0;  ///< cpu_ms_per_frame / balanced's on the same appearance (detection stage)
  int frame_step = 1;               ///< linking: every this many frames of the footage
  double link_recall = 0;           ///< true links reproduced (synth::score_links), [0, 1]
  std::size_t identity_switches = 0;
  /// On the Pareto front of its appearance and stage: no other setting there is
  /// both cheaper (CPU ms/frame) and more accurate (detection: centre RMSE at no
  /// lower recall; linking: link recall at no more switches, same frame step).
  bool pareto = false;
};

/// Renders the footage (or reads the given one) and measures every setting on
/// each appearance. ConfigError when only one of footage / truth is given.
std::vector<TradeoffRow> run_tradeoff(const TradeoffOptions& options);

nlohmann::json to_json(const TradeoffRow& row);

/// OUT/tradeoff.csv, OUT/tradeoff.json (options and rows) and OUT/tradeoff.png
/// (centre RMSE against CPU ms/frame, log x; skipped with a warning without gnuplot).
void write_tradeoff(const std::vector<TradeoffRow>& rows, const TradeoffOptions& options, const OutputDir& out);

}  // namespace ptv::pipeline
