#include "ptv/pipeline/track.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::pipeline {

namespace {

// The first frames skipped (OnBadFrame::skip), for run.json: which and why.
nlohmann::json skipped_json(const std::vector<io::SkippedFrame>& skipped) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < skipped.size() && k < 100; ++k)
    list.push_back({{"index", skipped[k].index}, {"origin", skipped[k].origin}, {"reason", skipped[k].reason}});
  return list;
}

// Seconds and frames/s of each stage (null rate when a stage took no measurable time).
nlohmann::json timing_json(std::chrono::steady_clock::duration read, std::chrono::steady_clock::duration detect_link,
                           std::int64_t n_frames) {
  const auto stage = [n_frames](std::chrono::steady_clock::duration d) {
    const double s = std::chrono::duration<double>(d).count();
    return nlohmann::json{{"seconds", s},
                          {"frames_per_s", s > 0 ? nlohmann::json(static_cast<double>(n_frames) / s) : nlohmann::json()}};
  };
  return {{"read_decode", stage(read)}, {"detect_link", stage(detect_link)}};
}

// Detections whose typical quality is this low look little like disks: on
// frames of pure noise the median quality is ~0.5, on footage of disks 0.8-0.98
// (0.58 on strongly defocused back-lit footage with the default method).
constexpr double kWeakMedianQuality = 0.55;

// What a run should be told about its detections (none: an empty list).
nlohmann::json tracking_warnings(const PixelTracks& points) {
  nlohmann::json warnings = nlohmann::json::array();
  std::vector<double> quality;
  quality.reserve(points.size());
  for (const auto& p : points) quality.push_back(p.quality);
  if (quality.empty()) {
    warnings.push_back("no particle detected in any frame: check the radius range (--radius-px, mm_per_px, "
                       "diameter_mm) and the polarity");
  } else if (const double q = median(quality); q < kWeakMedianQuality) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "the detections look little like disks (median quality %.2f < %.2f): is this footage of "
                  "particles of this size? Check the radius range and the polarity, or let `ptv tune` choose",
                  q, kWeakMedianQuality);
    warnings.push_back(text);
  }
  return warnings;
}

}  // namespace

FrameDetections detect_and_link(imaging::Detector& detector, tracking::Linker& linker, const cv::Mat& image,
                                std::int64_t frame) {
  // Where the active tracks expect their particles (those missed within
  // memory too): refined there on track-guided frames (full_detect_every),
  // extra seeds with seed_from_previous.
  auto dets = detector.detect_guided(
      image, frame, detector.uses_expected_positions() ? linker.expected_positions(frame) : std::vector<Detection>{});
  linker.add_frame(dets);
  return dets;
}

const KnownKeys& config_keys() {
  static const KnownKeys keys = join_keys({calib::known_keys(),
                                           {"frames.channel", "frames.first", "frames.last", "frames.step"},  // frame_options
                                           imaging::known_keys(), tracking::known_keys(), analysis::known_keys(),
                                           run_info_known_keys()});
  return keys;
}

imaging::DetectParams detection_params(const Config& config, const calib::Calibration& calibration,
                                       const DetectOverrides& o) {
  std::optional<imaging::DetectMode> mode;
  if (!o.mode.empty()) mode = imaging::parse_detect_mode(o.mode, "--mode");
  imaging::DetectParams p = imaging::detect_params(config, calibration, mode);
  if (o.radius_px) {
    const auto [lo, hi] = *o.radius_px;
    if (!(lo > 0 && hi >= lo && std::isfinite(hi)))
      throw ConfigError(describe("--radius-px", "expected 0 < MIN <= MAX (px), got " + format_exact(lo) + "," + format_exact(hi)));
    p.r_min_px = lo;
    p.r_max_px = hi;
  }
  if (!o.method.empty()) p.refinement = imaging::parse_refinement(o.method, "--method");
  if (!o.polarity.empty()) p.polarity = imaging::parse_polarity(o.polarity, "--polarity");
  if (o.min_quality) p.min_quality = *o.min_quality;
  imaging::validate(p);
  return p;
}

io::FrameSourceOptions frame_options(const TrackOptions& o) {
  const Config& config = o.config;
  io::FrameSourceOptions fo;
  fo.channel = o.channel.empty() ? config.get_string("frames.channel", "grey") : o.channel;
  fo.on_bad_frame = o.on_bad_frame;
  if (!o.frames.empty()) {
    fo.selection = io::parse_frame_selection(o.frames, "--frames");
  } else {
    fo.selection.first = config.get_int("frames.first", 0);
    if (auto last = config.get_int("frames.last")) fo.selection.last = *last;
    fo.selection.step = config.get_int("frames.step", 1);
    if (fo.selection.first < 0) throw ConfigError(describe(config.where("frames.first"), "must be >= 0"));
    if (fo.selection.step < 1) throw ConfigError(describe(config.where("frames.step"), "must be >= 1"));
  }
  return fo;
}

TrackResult track_footage(const TrackOptions& o, const FrameCallback& on_frame) {
  TrackResult r;
  r.config = o.config;
  r.calibration = calib::apply(calib::load_calibration(r.config), o.calibration);
  r.config.reject_unknown_keys(config_keys());
  const auto frame_opts = frame_options(o);
  auto source = io::open_frames(o.input, frame_opts);
  const auto& info = source->info();
  r.width = info.width;
  r.height = info.height;
  std::string fps_source = "default";
  if (o.calibration.fps) fps_source = "--fps";
  else if (r.config.has("camera.fps")) fps_source = r.config.name();
  else if (info.fps) {
    r.calibration.fps = *info.fps;
    fps_source = "file header";
  }

  if (o.auto_scale) {
    // Detect in a few frames over a wide radius range, then rescale.
    auto probe_cal = r.calibration;
    probe_cal.diameter_range_mm = std::array<double, 2>{0.6 * r.calibration.diameter_mm, 1.6 * r.calibration.diameter_mm};
    DetectOverrides probe_overrides = o.detect;
    probe_overrides.radius_px.reset();
    const auto probe_params = detection_params(r.config, probe_cal, probe_overrides);
    auto probe = io::open_frames(o.input, frame_opts);
    std::vector<double> radii;
    io::Frame frame;
    for (int k = 0; k < 5 && probe->next(frame); ++k)
      for (const auto& d : imaging::detect(frame.image, frame.index, probe_params, &r.calibration.masks).detections)
        radii.push_back(d.r);
    const double before = r.calibration.mm_per_px;
    r.calibration.mm_per_px = calib::auto_scale_mm_per_px(radii, r.calibration.diameter_mm);
    if (!o.quiet)
      std::fprintf(stderr, "auto-scale: median bead diameter %.3f px over %zu detections -> %.5g mm/px (was %.5g)\n",
                   2 * median(radii), radii.size(), r.calibration.mm_per_px, before);
  }

  r.detect_params = detection_params(r.config, r.calibration, o.detect);
  const auto& detect_params = r.detect_params;
  const auto link_params = tracking::link_params(r.config, r.calibration);
  if (!o.quiet) {
    std::fprintf(stderr, "input: %s\n", info.description.c_str());
    std::fprintf(stderr, "calibration: %s (fps from %s)\n", calib::summary(r.calibration, r.width, r.height).c_str(),
                 fps_source.c_str());
  }

  tracking::Linker linker(link_params);
  imaging::Detector detector(detect_params, &r.calibration.masks, o.threads);
  Progress progress("track", info.frame_count, "frames", !o.quiet);
  io::Frame frame;
  std::int64_t n_frames = 0, n_detections = 0;
  std::optional<std::int64_t> first_frame, last_frame;
  // Reading+decoding is timed apart from detection+linking (the on_frame
  // callback, overlays, is in neither).
  using Clock = std::chrono::steady_clock;
  Clock::duration read_time{}, detect_link_time{};
  for (;;) {
    const auto t0 = Clock::now();
    if (!source->next(frame)) break;
    const auto t1 = Clock::now();
    auto dets = detect_and_link(detector, linker, frame.image, frame.index);
    detect_link_time += Clock::now() - t1;
    read_time += t1 - t0;
    n_detections += static_cast<std::int64_t>(dets.detections.size());
    if (on_frame) on_frame(frame, dets);
    if (!first_frame) first_frame = frame.index;
    last_frame = frame.index;
    progress.update(++n_frames);
  }
  progress.finish();
  // Skipped frames are said, not only counted in run.json.
  for (const auto& k : source->skipped())
    std::fprintf(stderr, "warning: skipped frame %lld (%s): %s\n", static_cast<long long>(k.index), k.origin.c_str(),
                 k.reason.c_str());
  if (n_frames == 0) throw InputError(describe(o.input.string(), "no frames in the selected range"));
  r.pixels = linker.finish();

  RunInfo run = run_info_from_config(r.config);
  run.source_kind = "footage";
  run.source = o.input.string();
  r.trajectories = calib::to_physical(r.pixels, r.calibration, r.width, r.height, run);

  // Track-length statistics for the summary.
  std::map<std::int64_t, std::int64_t> lengths;
  for (const auto& p : r.pixels) ++lengths[p.particle];
  std::vector<double> len;
  for (const auto& [id, n] : lengths) len.push_back(static_cast<double>(n));
  r.summary = {{"frames", n_frames},
               {"first_frame", *first_frame},
               {"last_frame", *last_frame},
               {"detections", n_detections},
               {"detections_per_frame", static_cast<double>(n_detections) / static_cast<double>(n_frames)},
               {"tracks", lengths.size()},
               {"track_points", r.pixels.size()},
               {"median_track_length_frames", json_or_null(median(len))},  // null: no tracks
               {"fps_source", fps_source},
               {"on_bad_frame", io::to_string(o.on_bad_frame)},
               {"frames_skipped", source->skipped().size()},
               {"skipped_frames", skipped_json(source->skipped())},
               {"detect_mode", o.detect.mode.empty() ? r.config.get_string("detect.mode", "balanced") : o.detect.mode},
               {"threads", o.threads},
               {"timing", timing_json(read_time, detect_link_time, n_frames)}};
  if (const auto a = imaging::to_json(detector.appearance()); !a.is_null()) r.summary["appearance"] = a;
  if (const auto g = detector.guided(); g.guided_frames > 0) r.summary["guided"] = imaging::to_json(g);
  r.summary["warnings"] = tracking_warnings(r.pixels);
  for (const auto& w : r.summary["warnings"]) std::fprintf(stderr, "warning: %s\n", w.get<std::string>().c_str());
  r.parameters = {{"calibration", calib::to_json(r.calibration, r.width, r.height)},
                  {"run", to_json(r.trajectories.info)},
                  {"config", r.config.to_json()},
                  {"config_file", r.config.name()},
                  {"input", {{"path", o.input.string()}, {"description", info.description}, {"kind", info.kind},
                             {"width_px", info.width}, {"height_px", info.height}, {"bit_depth", info.bit_depth}}},
                  {"tracking_summary", r.summary}};
  return r;
}

void write_track_outputs(const TrackResult& r, const OutputDir& out) {
  io::write_tracks_csv(out.file("tracks.csv"), r.pixels, &r.trajectories);
  io::H5mdOptions h5;
  h5.frame_interval_s = r.trajectories.frame_interval_s;
  h5.with_pixels = true;
  h5.box_mm = {r.width * r.calibration.mm_per_px, r.height * r.calibration.mm_per_px};
  io::write_trajectories_h5(out.file("tracks.h5"), r.trajectories, &r.pixels, r.parameters, h5);
  write_text_atomic(out.file("run.json"), r.parameters.dump(2) + "\n");
}

std::string describe_tracking(const TrackResult& r) {
  const auto& s = r.summary;
  std::ostringstream o;
  o << "frames " << s["frames"].get<std::int64_t>() << " (" << s["first_frame"].get<std::int64_t>() << ".."
    << s["last_frame"].get<std::int64_t>() << "), " << format_sig(s["detections_per_frame"].get<double>(), 4)
    << " detections/frame, " << s["tracks"].get<std::size_t>() << " tracks, median length "
    << (s["median_track_length_frames"].is_null() ? std::string("-") : format_sig(s["median_track_length_frames"].get<double>(), 4))
    << " frames\n"
    << "calibration: " << calib::summary(r.calibration, r.width, r.height);
  return o.str();
}

}  // namespace ptv::pipeline
