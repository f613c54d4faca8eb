#pragma once
// Footage -> detections -> tracks -> physical trajectories: the PTV chain that
// `ptv track`, `ptv analyze` and the Python module share.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/tracking/link.hpp"
#include "ptv/io/frames.hpp"

namespace ptv::pipeline {

/// Detection settings from the caller (command-line flags), applied over the
/// config's [detect] section. Empty/absent: the config (or its default) holds.
/// Precedence, lowest first: defaults, the mode (`mode` here, else the
/// config's [detect] mode), the config's other [detect] keys, the fields below.
struct DetectOverrides {
  std::string mode;                                ///< fast|balanced|accurate (replaces [detect] mode)
  std::optional<std::array<double, 2>> radius_px;  ///< [min, max], px
  std::string method;                              ///< none|centroid|outline|model
  std::string polarity;                            ///< auto|dark-on-bright|bright-on-dark
  std::optional<double> min_quality;               ///< [0, 1]
};

/// [detect] of `config` over the calibration's radius range, then `o` on top;
/// validated (ConfigError names the flag or key and the value).
imaging::DetectParams detection_params(const Config& config, const calib::Calibration& calibration,
                                       const DetectOverrides& o = {});

/// Every key of a PTV config: what the tracking chain and the statistics read
/// (calib, [frames], imaging, tracking, analysis, [run]). `ptv track`, `detect`,
/// `stats` and `analyze` refuse any other key (Config::reject_unknown_keys).
const KnownKeys& config_keys();

struct TrackOptions {
  std::filesystem::path input;              ///< image folder, image file, video, Photron .cih/.cihx
  /// Frames from elsewhere (the Python module's arrays): when set, called
  /// instead of io::open_frames(input, ...) with the channel and selection;
  /// `input` then only names the source in messages and run.json.
  std::function<std::unique_ptr<io::FrameSource>(const io::FrameSourceOptions&)> open_source;
  Config config;                            ///< loaded TOML config (empty: defaults)
  calib::CalibrationOverrides calibration;  ///< flags over the config's camera/cell values
  std::string channel;                      ///< empty: [frames] channel, else grey
  std::string frames;                       ///< "FIRST[:LAST[:STEP]]"; empty: [frames] first/last/step
  bool auto_scale = false;                  ///< measure mm_per_px from the median bead diameter
  io::OnBadFrame on_bad_frame = io::OnBadFrame::error;  ///< undecodable frames: stop, or skip and count them
  DetectOverrides detect;
  /// [run] values from the caller (flags) over the config's: they go into the
  /// trajectories' RunInfo and run.json. Empty/absent: the config holds.
  struct RunOverrides {
    std::string obstacle_shape;
    std::optional<double> exit_width_mm, obstacle_height_mm;
  } run;
  /// Threads for detection, >= 1: the track-guided frames of mode fast share
  /// their disks among them (the detections do not depend on the count).
  int threads = 1;
  bool quiet = false;                       ///< no progress or notes on stderr
};

struct TrackResult {
  /// The tables (track_footage). track_footage_to leaves both empty but for
  /// trajectories.info and frame_interval_s: its rows are in the files.
  PixelTracks pixels;
  Trajectories trajectories;
  calib::Calibration calibration;
  Config config;
  imaging::DetectParams detect_params;
  int width = 0, height = 0;
  /// Counts and rates, printed and stored in run.json; "timing": seconds and
  /// frames/s spent reading+decoding frames, and in detection+linking.
  nlohmann::json summary;
  nlohmann::json parameters;  ///< calibration, run, config, detection/linking params
  /// What streaming held in memory (track_footage_to; zeros otherwise), the
  /// most at any frame: rows waiting for their track to reach
  /// min_track_length or end (tracking::FinalFrames), those frames, and the
  /// rows the linker holds (at most 2 per active track).
  struct Streaming {
    std::size_t max_rows_waiting = 0, max_frames_waiting = 0, max_linker_rows = 0;
  } streaming;
};

/// How the link search radius is chosen: as the config (or the default) says,
/// or, when the config gives none and the detector decides from the footage
/// (modes auto, fast), from the bead radius of the first frame
/// (tracking::bead_search_radius_px), before that frame is linked.
enum class LinkRadius { as_given, from_beads };

/// One frame of the chain: detect (given the linker's expected positions when
/// the detector's params use them: seed_from_previous, full_detect_every), then link.
/// Returns the frame's detections; `rows` (optional) gets the linker's rows of
/// the frame (Linker::add_frame: provisional w.r.t. min_track_length).
FrameDetections detect_and_link(imaging::Detector& detector, tracking::Linker& linker, const cv::Mat& image,
                                std::int64_t frame, std::vector<PixelTrackPoint>* rows = nullptr,
                                LinkRadius link_radius = LinkRadius::as_given);

/// What the detector's first frame decided (modes auto, fast: the radius
/// range, outline or model), a line each, for stderr; empty when nothing was.
std::vector<std::string> decision_lines(const imaging::Detector& detector);

/// Frame source options from `o` (channel, frames) over the config's [frames].
io::FrameSourceOptions frame_options(const TrackOptions& o);

/// Called for every frame read, with its detections (overlays, live views).
using FrameCallback = std::function<void(const io::Frame& frame, const FrameDetections& detections)>;

/// Runs the whole PTV chain, with progress on stderr unless o.quiet, and
/// returns the tables in memory (~190 bytes per track point at the peak: the
/// linker's rows, the pixel table, the physical table): for the Python module
/// and callers that need the table.
TrackResult track_footage(const TrackOptions& o, const FrameCallback& on_frame = {});

/// Writes tracks.csv, tracks.h5 and run.json into the output folder.
void write_track_outputs(const TrackResult& result, const OutputDir& out);

/// The same chain, and the same files as track_footage + write_track_outputs
/// (tracks.csv byte for byte, tracks.h5 equal in content, run.json but for
/// timing), written while tracking: each frame's rows go to tracks.csv and
/// tracks.h5 in `out`'s staging folder as soon as they are final (at once with
/// min_track_length 1; else when each of the frame's tracks reached the minimum
/// or ended, tracking::FinalFrames), so memory does not grow with the number of
/// frames: it follows the particles in view, plus 8 bytes per track for the
/// summary's track lengths. run.json and tracks.h5's /parameters are written
/// at the end. The files are in the staging folder until out.commit(): a run
/// that fails leaves none that looks whole (docs/robustness.md). The result
/// has no tables (pixels and trajectories.points empty).
TrackResult track_footage_to(const TrackOptions& o, const OutputDir& out, const FrameCallback& on_frame = {});

/// Human summary of a tracking run (a few lines).
std::string describe_tracking(const TrackResult& result);

}  // namespace ptv::pipeline
