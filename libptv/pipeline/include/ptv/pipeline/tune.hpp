#pragma once
// `ptv tune`: detection and linking settings chosen from the footage itself,
// without ground truth (docs/imaging.md, "Tuning from the footage").
//
//   frames (the first 10 by default, >= 5) read once, kept in memory
//   -> radius range: a scan of frame 0 (the given range, or octaves when the
//      bead size is not given), then the 5th-95th percentile of the fitted radii
//   -> link search radius: max(3 x p95 nearest displacement, 0.3 d), below half
//      the neighbour spacing
//   -> candidates (method x hough_param2; then the best with each explicit
//      polarity and outline edge; then the best with seed_from_previous
//      toggled and with a 10 % wider radius range; then `model` on the best's
//      settings), each detected and linked on every frame and scored
//   -> chosen: the best coverage (detections in long tracks per frame, times
//      1 - the count's frame-to-frame relative std); of those within 0.5 % of
//      it, the lowest jitter.
#include <array>
#include <cstdint>
#include <optional>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/frames.hpp"

namespace ptv::pipeline {

struct TuneOptions {
  std::filesystem::path input;              ///< as TrackOptions::input
  Config config;                            ///< base config: calibration, masks, other [detect]/[link] keys kept
  calib::CalibrationOverrides calibration;  ///< flags over the config's camera/cell values
  std::string channel;                      ///< empty: [frames] channel, else grey
  std::string frames;                       ///< "FIRST[:LAST[:STEP]]"; empty: the first kDefaultTuneFrames
  io::OnBadFrame on_bad_frame = io::OnBadFrame::error;
  /// Radius range scanned in the first frame, px (--radius-px); absent: the
  /// config's detect.radius_px or bead size, else octaves of radius.
  std::optional<std::array<double, 2>> radius_px;
  /// Refinement methods tried (outline, centroid, model, none); model is tried
  /// last, once, on the best other candidate's settings.
  std::vector<std::string> methods = {"outline", "centroid", "model"};
  /// Hough accumulator thresholds tried (votes).
  std::vector<double> hough_param2 = {8, 11, 15, 20};
  /// Also try the best candidate with each explicit polarity and outline edge.
  bool try_polarity = true;
  /// Also try the best with seed_from_previous toggled and a 10 % wider radius range.
  bool try_sequence = true;
  bool quiet = false;  ///< no progress or notes on stderr
};

/// Frames read when --frames is not given.
inline constexpr int kDefaultTuneFrames = 10;
/// Jitter is a quadratic fit over windows of 7 frames (all the frames when
/// there are only 5 or 6: short sequences can still be tuned).
inline constexpr int kJitterWindowFrames = 7;
inline constexpr int kMinTuneFrames = 5;

/// What one candidate's detections and tracks give on the tuning frames.
struct TuneScores {
  double detections_per_frame = 0;
  double detections_rel_std = 0;     ///< std / mean of the per-frame count
  double long_track_share = 0;       ///< of detections, those in tracks spanning >= 80 % of the frames
  double long_per_frame = 0;         ///< detections in long tracks per frame
  double coverage = 0;               ///< long_per_frame * (1 - min(1, detections_rel_std)): the primary score
  double jitter_px = 0;              ///< median over long tracks of the RMS residual of quadratic fits over 7-frame windows (5-6 on shorter sequences; per degree of freedom), 2D, px; NaN: none
  double radius_rel_std = 0;         ///< std / mean of the fitted radii
  double seconds_per_frame = 0;      ///< detection + linking time
};

/// Scores of per-frame detections linked into `tracks` (frames in order).
TuneScores score_tracking(const std::vector<FrameDetections>& frames, const PixelTracks& tracks);

struct TuneCandidate {
  std::string stage;  ///< "as given", "method x hough_param2", "polarity", "outline edge", "seed from previous", "radius range", "model"
  std::string method, polarity, outline_edge;
  double hough_param2 = 0;
  bool seed_from_previous = false;
  double r_min_px = 0, r_max_px = 0;
  TuneScores scores;
  nlohmann::json to_json() const;
};

struct TuneResult {
  std::vector<TuneCandidate> candidates;
  std::size_t chosen = 0;
  std::string reason;  ///< why `chosen`, naming the deciding scores
  double r_min_px = 0, r_max_px = 0;  ///< the chosen radius range, px
  nlohmann::json radius_scan;  ///< how the radius range was found
  double search_radius_px = 0;
  nlohmann::json link_scan;    ///< displacement and spacing measured
  std::string config_toml;     ///< the base config with the chosen [detect] / [link] keys set
  calib::Calibration calibration;
  std::vector<std::int64_t> frame_indices;
  io::Frame first_frame;                  ///< for the overlays
  FrameDetections first_detections;       ///< the chosen settings on first_frame
  imaging::DetectParams chosen_params;
  nlohmann::json parameters;              ///< input, calibration, options: stored in tune.json
};

/// Runs the tuning (progress on stderr unless o.quiet). ConfigError names the
/// flag and value for fewer than kMinTuneFrames frames or impossible options.
TuneResult tune(const TuneOptions& o);

/// config.toml, tune.json, overlay_NNNNNN.png (the chosen settings on the first frame).
void write_tune_outputs(const TuneResult& r, const OutputDir& out);

/// Table of candidates and the choice, for stdout.
std::string describe_tune(const TuneResult& r);

}  // namespace ptv::pipeline
