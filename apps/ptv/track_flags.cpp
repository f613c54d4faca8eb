#include "track_flags.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "ptv/core/error.hpp"
#include "ptv/core/thread_pool.hpp"
#include "ptv/pipeline/overlay.hpp"

namespace ptv::cli {

namespace {
std::array<double, 2> parse_pair(const std::string& text, const std::string& flag) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument(text);
    std::size_t u1 = 0, u2 = 0;
    const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
    const double lo = std::stod(a, &u1), hi = std::stod(b, &u2);
    if (u1 != a.size() || u2 != b.size()) throw std::invalid_argument(text);
    if (!(lo > 0 && hi >= lo && std::isfinite(hi))) throw std::invalid_argument(text);
    return {lo, hi};
  } catch (const std::exception&) {
    throw ConfigError(describe(flag, "expected MIN,MAX with 0 < MIN <= MAX (px), got '" + text + "'"));
  }
}
}  // namespace

pipeline::DetectOverrides DetectFlags::overrides() const {
  pipeline::DetectOverrides o;
  if (!radius_px.empty()) o.radius_px = parse_pair(radius_px, "--radius-px");
  o.mode = mode;
  o.method = method;
  o.polarity = polarity;
  o.min_quality = min_quality;
  if (overlay_frames < 0)
    throw ConfigError(describe("--overlay-frames", "must be >= 0, got " + std::to_string(overlay_frames)));
  return o;
}

void add_detect_flags(CLI::App& sub, DetectFlags& f) {
  sub.add_option("--mode", f.mode,
                 "detection preset auto|fast|balanced|accurate (default: [detect] mode, else auto: the first frame "
                 "decides the radius range and outline or model, track-guided frames between full detections); "
                 "--method and explicit [detect] keys win over it");
  sub.add_option("--radius-px", f.radius_px, "radius search range MIN,MAX in px, kept as given (default: the calibration's +-15%, which modes "
                 "auto and fast check against the first frame)");
  sub.add_option("--method", f.method, "sub-pixel refinement: outline|centroid|none|model (default: modes auto and fast decide outline or "
                 "model from the first frame; balanced outline; accurate model)");
  sub.add_option("--polarity", f.polarity, "auto|dark-on-bright|bright-on-dark (default auto)");
  sub.add_option("--min-quality", f.min_quality, "drop detections below this quality, [0,1] (default 0.3)");
  sub.add_flag("--overlay", f.overlay, "write overlay_NNNNNN.png with the detected circles drawn");
  sub.add_option("--overlay-frames", f.overlay_frames, "overlays for at most this many frames (default 5)");
}

pipeline::TrackOptions TrackFlags::options(bool quiet) const {
  pipeline::TrackOptions o;
  o.input = input;
  o.config = calibration.config_path.empty() ? Config() : Config::load(calibration.config_path);
  o.calibration = calibration.overrides();
  o.channel = channel;
  o.frames = frames;
  o.auto_scale = auto_scale;
  o.on_bad_frame = io::parse_on_bad_frame(on_bad_frame, "--on-bad-frame");
  o.detect = detect.overrides();
  check_thread_count(threads, "--threads");
  o.threads = threads;
  o.quiet = quiet;
  return o;
}

void add_track_flags(CLI::App& sub, TrackFlags& f, bool with_auto_scale) {
  sub.add_option("FOOTAGE", f.input, "image folder, image file, video file, or Photron .cih/.cihx")->required();
  add_calibration_flags(sub, f.calibration);
  sub.add_option("--channel", f.channel, "colour input: grey|red|green|blue (default grey)");
  sub.add_option("--frames", f.frames, "frame range FIRST[:LAST[:STEP]] (inclusive, default all)");
  sub.add_option("--on-bad-frame", f.on_bad_frame,
                 "a frame that cannot be decoded: error (stop, naming it; default) or skip (go on, count it in run.json)");
  sub.add_option("--threads", f.threads,
                 "threads for detection (the track-guided frames of --mode fast; results do not depend on it), "
                 "at most the cores (default 1)");
  if (with_auto_scale)
    sub.add_flag("--auto-scale", f.auto_scale, "derive mm/px from the median detected bead diameter");
  add_detect_flags(sub, f.detect);
}

pipeline::FrameCallback overlay_writer(const DetectFlags& flags, const OutputDir& out) {
  if (!flags.overlay || flags.overlay_frames <= 0) return {};
  auto written = std::make_shared<int>(0);
  const int limit = flags.overlay_frames;
  return [written, limit, &out](const io::Frame& frame, const FrameDetections& dets) {
    if (*written >= limit) return;
    char name[64];
    std::snprintf(name, sizeof name, "overlay_%06lld.png", static_cast<long long>(frame.index));
    pipeline::write_overlay(out.file(name), frame.image, dets.detections);
    ++*written;
  };
}

}  // namespace ptv::cli
