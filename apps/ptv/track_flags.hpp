#pragma once
// Flags of the commands that detect and track (`ptv detect`, `ptv track`,
// `ptv analyze`), mapped onto ptv::pipeline's options.
#include <string>

#include "cli.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/pipeline/track.hpp"

namespace ptv::cli {

/// --mode, --radius-px, --method, --polarity, --min-quality, --overlay, --overlay-frames
struct DetectFlags {
  std::string mode, radius_px, method, polarity;
  std::optional<double> min_quality;
  bool overlay = false;
  int overlay_frames = 5;
  pipeline::DetectOverrides overrides() const;
};
void add_detect_flags(CLI::App& sub, DetectFlags& flags);

/// FOOTAGE, calibration flags, --channel, --frames, detection flags (and --auto-scale for tracking).
struct TrackFlags {
  std::string input;
  CalibrationFlags calibration;
  std::string channel;  ///< empty: config frames.channel or "grey"
  std::string frames;   ///< "FIRST[:LAST[:STEP]]", empty: config or all
  bool auto_scale = false;
  std::string on_bad_frame = "error";  ///< --on-bad-frame error|skip
  int threads = 1;                     ///< --threads (track-guided refinement, mode fast)
  DetectFlags detect;
  /// The pipeline's options: the config loaded, the flags applied.
  pipeline::TrackOptions options(bool quiet) const;
};
void add_track_flags(CLI::App& sub, TrackFlags& flags, bool with_auto_scale = true);

/// Writes overlay_NNNNNN.png into `out` for the first `flags.overlay_frames`
/// frames when --overlay is given (nothing otherwise).
pipeline::FrameCallback overlay_writer(const DetectFlags& flags, const OutputDir& out);

}  // namespace ptv::cli
