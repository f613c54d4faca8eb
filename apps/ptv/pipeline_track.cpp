#include "pipeline_track.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::cli {

namespace {

const std::vector<std::string> kKnownKeys = {"camera.", "particles.", "cell.", "mask.", "frames.", "detect.",
                                             "link.",   "stats.",     "run."};

std::string fmt(double v, const char* f = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}


imaging::DetectParams detection_params(const TrackFlags& flags, Config config, const calib::Calibration& c) {
  if (!flags.method.empty()) {
    // The flag overrides [detect] method: re-parse with the key replaced.
    auto table = config.table();
    if (!table.contains("detect")) table.insert("detect", toml::table{});
    table["detect"].as_table()->insert_or_assign("method", flags.method);
    std::ostringstream s;
    s << table;
    config = Config::parse(s.str(), config.name() + " (+ --method " + flags.method + ")");
  }
  return imaging::detect_params(config, c);
}

}  // namespace

io::FrameSourceOptions frame_options(const TrackFlags& flags, const Config& config) {
  io::FrameSourceOptions o;
  o.channel = flags.channel.empty() ? config.get_string("frames.channel", "grey") : flags.channel;
  if (!flags.frames.empty()) {
    auto r = parse_frame_range(flags.frames, "--frames");
    o.selection = {r.first, r.last, r.step};
  } else {
    o.selection.first = config.get_int("frames.first", 0);
    if (auto last = config.get_int("frames.last")) o.selection.last = *last;
    o.selection.step = config.get_int("frames.step", 1);
    if (o.selection.first < 0) throw ConfigError(describe(config.where("frames.first"), "must be >= 0"));
    if (o.selection.step < 1) throw ConfigError(describe(config.where("frames.step"), "must be >= 1"));
  }
  return o;
}

FrameRange parse_frame_range(const std::string& text, const std::string& where) {
  FrameRange r;
  std::vector<std::string> parts;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ':')) parts.push_back(part);
  if (parts.empty() || parts.size() > 3)
    throw ConfigError(describe(where, "expected first:last:step, got '" + text + "'"));
  auto parse = [&](const std::string& p, const char* name) -> std::optional<std::int64_t> {
    if (p.empty()) return std::nullopt;
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(p, &used);
    } catch (...) {
      used = 0;
    }
    if (used != p.size()) throw ConfigError(describe(where, std::string(name) + " is not an integer: '" + p + "'"));
    return v;
  };
  if (auto v = parse(parts[0], "first")) r.first = *v;
  if (parts.size() > 1) r.last = parse(parts[1], "last");
  if (parts.size() > 2)
    if (auto v = parse(parts[2], "step")) r.step = *v;
  if (r.first < 0) throw ConfigError(describe(where, "first must be >= 0"));
  if (r.step < 1) throw ConfigError(describe(where, "step must be >= 1"));
  if (r.last && *r.last < r.first) throw ConfigError(describe(where, "last is before first"));
  return r;
}

void add_track_flags(CLI::App& sub, TrackFlags& f) {
  sub.add_option("INPUT", f.input, "image folder, video file, or Photron .cih/.cihx")->required();
  add_calibration_flags(sub, f.calibration);
  sub.add_option("--channel", f.channel, "colour input: grey|red|green|blue (default grey)");
  sub.add_option("--frames", f.frames, "frame range first:last:step (inclusive, default all)");
  sub.add_flag("--auto-scale", f.auto_scale, "derive mm/px from the median detected bead diameter");
  sub.add_option("--method", f.method, "sub-pixel refinement: none|centroid|outline (default outline)");
}

TrackResult run_tracking(const TrackFlags& flags, bool quiet) {
  TrackResult r;
  r.calibration = flags.calibration.calibration(r.config);
  r.config.reject_unknown_keys(kKnownKeys);
  const auto frame_opts = frame_options(flags, r.config);
  auto source = io::open_frames(flags.input, frame_opts);
  const auto& info = source->info();
  r.width = info.width;
  r.height = info.height;
  std::string fps_source = "default";
  if (flags.calibration.fps) fps_source = "--fps";
  else if (r.config.has("camera.fps")) fps_source = r.config.name();
  else if (info.fps) {
    r.calibration.fps = *info.fps;
    fps_source = "file header";
  }

  if (flags.auto_scale) {
    // Detect in a few frames over a wide radius range, then rescale.
    auto probe_cal = r.calibration;
    probe_cal.diameter_range_mm = std::array<double, 2>{0.6 * r.calibration.diameter_mm, 1.6 * r.calibration.diameter_mm};
    auto probe_params = detection_params(flags, r.config, probe_cal);
    auto probe = io::open_frames(flags.input, frame_opts);
    std::vector<double> radii;
    io::Frame frame;
    for (int k = 0; k < 5 && probe->next(frame); ++k)
      for (const auto& d : imaging::detect(frame.image, frame.index, probe_params, &r.calibration.masks).detections)
        radii.push_back(d.r);
    const double before = r.calibration.mm_per_px;
    r.calibration.mm_per_px = calib::auto_scale_mm_per_px(radii, r.calibration.diameter_mm);
    if (!quiet)
      std::fprintf(stderr, "auto-scale: median bead diameter %.3f px over %zu detections -> %.5g mm/px (was %.5g)\n",
                   2 * median(radii), radii.size(), r.calibration.mm_per_px, before);
  }

  const auto detect_params = detection_params(flags, r.config, r.calibration);
  const auto link_params = tracking::link_params(r.config, r.calibration);
  if (!quiet) {
    std::fprintf(stderr, "input: %s\n", info.description.c_str());
    std::fprintf(stderr, "calibration: %s (fps from %s)\n", calib::summary(r.calibration, r.width, r.height).c_str(),
                 fps_source.c_str());
  }

  tracking::Linker linker(link_params);
  Progress progress("track", info.frame_count, "frames", !quiet);
  io::Frame frame;
  std::int64_t n_frames = 0, n_detections = 0;
  std::optional<std::int64_t> first_frame, last_frame;
  while (source->next(frame)) {
    // [detect] seed_from_previous: re-detect where the active tracks expect
    // their particles (those missed within memory too), besides Hough's seeds.
    const std::vector<Detection> expected =
        detect_params.seed_from_previous ? linker.expected_positions(frame.index) : std::vector<Detection>{};
    auto dets = imaging::detect(frame.image, frame.index, detect_params, &r.calibration.masks, expected);
    n_detections += static_cast<std::int64_t>(dets.detections.size());
    linker.add_frame(dets);
    if (!first_frame) first_frame = frame.index;
    last_frame = frame.index;
    progress.update(++n_frames);
  }
  progress.finish();
  if (n_frames == 0) throw InputError(describe(flags.input, "no frames in the selected range"));
  r.pixels = linker.finish();

  RunInfo run;
  run.source_kind = "footage";
  run.source = flags.input;
  if (auto s = r.config.get_string("run.obstacle_shape")) run.obstacle_shape = *s;
  if (auto w = r.config.get_double("run.exit_width_mm")) run.exit_width_mm = w;
  if (auto l = r.config.get_double("run.obstacle_height_mm")) run.obstacle_height_mm = l;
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
               {"fps_source", fps_source}};
  r.parameters = {{"calibration", calib::to_json(r.calibration, r.width, r.height)},
                  {"run", to_json(r.trajectories.info)},
                  {"config", r.config.to_json()},
                  {"config_file", r.config.name()},
                  {"input", {{"path", flags.input}, {"description", info.description}, {"kind", info.kind},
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
    << s["last_frame"].get<std::int64_t>() << "), " << fmt(s["detections_per_frame"].get<double>())
    << " detections/frame, " << s["tracks"].get<std::size_t>() << " tracks, median length "
    << (s["median_track_length_frames"].is_null() ? std::string("-") : fmt(s["median_track_length_frames"].get<double>()))
    << " frames\n"
    << "calibration: " << calib::summary(r.calibration, r.width, r.height);
  return o.str();
}

}  // namespace ptv::cli
