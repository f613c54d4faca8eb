#pragma once
// Footage -> detections -> tracks -> physical trajectories, shared by `ptv track`
// and `ptv analyze`.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/io/frames.hpp"

namespace ptv::cli {

struct TrackFlags {
  std::string input;
  CalibrationFlags calibration;
  std::string channel;           ///< empty: config frames.channel or "grey"
  std::string frames;            ///< "first:last:step", empty: config or all
  bool auto_scale = false;       ///< measure mm_per_px from the median bead diameter
  std::string method;            ///< refinement override (none|centroid|outline)
};
void add_track_flags(CLI::App& sub, TrackFlags& flags);

struct TrackResult {
  PixelTracks pixels;
  Trajectories trajectories;
  calib::Calibration calibration;
  Config config;
  int width = 0, height = 0;
  nlohmann::json summary;     ///< counts and rates, printed and stored in run.json
  nlohmann::json parameters;  ///< calibration, run, config, detection/linking params
};

/// Runs the whole PTV chain, with progress on stderr unless quiet.
TrackResult run_tracking(const TrackFlags& flags, bool quiet);

/// Frame source options from the flags (--channel, --frames) over the config's [frames].
io::FrameSourceOptions frame_options(const TrackFlags& flags, const Config& config);

/// Writes tracks.csv, tracks.h5 and run.json into the output folder.
void write_track_outputs(const TrackResult& result, const OutputDir& out);

/// Human summary of a tracking run (a few lines).
std::string describe_tracking(const TrackResult& result);

/// Parses "first:last:step" (any part may be empty).
struct FrameRange {
  std::int64_t first = 0;
  std::optional<std::int64_t> last;
  std::int64_t step = 1;
};
FrameRange parse_frame_range(const std::string& text, const std::string& where);

}  // namespace ptv::cli
