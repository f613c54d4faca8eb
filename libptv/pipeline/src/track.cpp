#include "ptv/pipeline/track.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/tracking/final_frames.hpp"
#include "ptv/tracking/link.hpp"
#include "track_tally.hpp"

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

}  // namespace

FrameDetections detect_and_link(imaging::Detector& detector, tracking::Linker& linker, const cv::Mat& image,
                                std::int64_t frame, std::vector<PixelTrackPoint>* rows, LinkRadius link_radius) {
  // Where the active tracks expect their particles (those missed within
  // memory too): refined there on track-guided frames (full_detect_every),
  // extra seeds with seed_from_previous.
  auto dets = detector.detect_guided(
      image, frame, detector.uses_expected_positions() ? linker.expected_positions(frame) : std::vector<Detection>{});
  if (link_radius == LinkRadius::from_beads && linker.tracks_started() == 0 && !dets.detections.empty()) {
    // The median radius found on this first frame: the bead size itself, where
    // the decided radius range's midpoint leans to whichever end is wider.
    std::vector<double> radii;
    for (const auto& d : dets.detections)
      if (std::isfinite(d.r) && d.r > 0) radii.push_back(d.r);
    const auto& p = detector.params();
    const double bead_r = radii.empty() ? 0.5 * (p.r_min_px + p.r_max_px) : median(std::move(radii));
    linker.set_search_radius_px(tracking::bead_search_radius_px(bead_r));
  }
  auto linked = linker.add_frame(dets);
  if (rows) *rows = std::move(linked);
  return dets;
}

std::vector<std::string> decision_lines(const imaging::Detector& detector) {
  std::vector<std::string> out;
  const auto& d = detector.decisions();
  if (d.is_object() && d.contains("lines"))
    for (const auto& line : d.at("lines")) out.push_back(line.get<std::string>());
  return out;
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
  if (!o.mode.empty()) mode = imaging::parse_detect_mode(o.mode, option("mode"));
  imaging::DetectParams p = imaging::detect_params(config, calibration, mode);
  if (o.radius_px) {
    const auto [lo, hi] = *o.radius_px;
    if (!(lo > 0 && hi >= lo && std::isfinite(hi)))
      throw ConfigError(describe(option("radius_px"), "expected 0 < MIN <= MAX (px), got " + format_exact(lo) + "," + format_exact(hi)));
    p.r_min_px = lo;
    p.r_max_px = hi;
    p.choose_radius = false;
  }
  if (!o.method.empty()) {
    p.refinement = imaging::parse_refinement(o.method, option("method"));
    p.choose_refinement = false;
  }
  if (!o.polarity.empty()) p.polarity = imaging::parse_polarity(o.polarity, option("polarity"));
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
    fo.selection = io::parse_frame_selection(o.frames, option("frames"));
  } else {
    fo.selection.first = config.get_int("frames.first", 0);
    if (auto last = config.get_int("frames.last")) fo.selection.last = *last;
    fo.selection.step = config.get_int("frames.step", 1);
    if (fo.selection.first < 0) throw ConfigError(describe(config.where("frames.first"), "must be >= 0"));
    if (fo.selection.step < 1) throw ConfigError(describe(config.where("frames.step"), "must be >= 1"));
  }
  return fo;
}

namespace {

// What both paths share before the first frame: calibration, frame source,
// detector and linking settings.
struct Setup {
  TrackResult r;
  std::unique_ptr<io::FrameSource> source;
  std::string fps_source = "default";
  tracking::LinkParams link_params;
  LinkRadius link_radius = LinkRadius::as_given;
  RunInfo run;  // with the calibration used (calib::to_physical's info)
  std::unique_ptr<imaging::Detector> detector;
};

Setup prepare(const TrackOptions& o) {
  Setup s;
  TrackResult& r = s.r;
  r.config = o.config;
  r.calibration = calib::apply(calib::load_calibration(r.config), o.calibration);
  r.config.reject_unknown_keys(config_keys());
  const auto frame_opts = frame_options(o);
  const auto open = [&] { return o.open_source ? o.open_source(frame_opts) : io::open_frames(o.input, frame_opts); };
  s.source = open();
  const auto& info = s.source->info();
  r.width = info.width;
  r.height = info.height;
  if (o.calibration.fps) s.fps_source = option("fps");
  else if (r.config.has("camera.fps")) s.fps_source = r.config.name();
  else if (info.fps) {
    r.calibration.fps = *info.fps;
    s.fps_source = "file header";
  }

  if (o.auto_scale) {
    // Detect in a few frames over a wide radius range, then rescale.
    auto probe_cal = r.calibration;
    probe_cal.diameter_range_mm = std::array<double, 2>{0.6 * r.calibration.diameter_mm, 1.6 * r.calibration.diameter_mm};
    DetectOverrides probe_overrides = o.detect;
    probe_overrides.radius_px.reset();
    const auto probe_params = detection_params(r.config, probe_cal, probe_overrides);
    auto probe = open();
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
  // A bead size given on the command line is kept; the config's (or the
  // built-in paper camera's) is the first guess the footage may overrule.
  if (o.calibration.diameter_mm || o.auto_scale) r.detect_params.choose_radius = false;
  s.link_params = tracking::link_params(r.config, r.calibration);
  if (!r.config.has("link.search_radius_px") && !r.config.has("link.max_speed_mm_s") &&
      (r.detect_params.choose_radius || r.detect_params.choose_refinement))
    s.link_radius = LinkRadius::from_beads;
  if (!o.quiet) {
    std::fprintf(stderr, "input: %s\n", info.description.c_str());
    std::fprintf(stderr, "calibration: %s (fps from %s)\n", calib::summary(r.calibration, r.width, r.height).c_str(),
                 s.fps_source.c_str());
  }

  RunInfo run = run_info_from_config(r.config);
  if (!o.run.obstacle_shape.empty()) run.obstacle_shape = o.run.obstacle_shape;
  if (o.run.exit_width_mm) run.exit_width_mm = o.run.exit_width_mm;
  if (o.run.obstacle_height_mm) run.obstacle_height_mm = o.run.obstacle_height_mm;
  run.source_kind = "footage";
  run.source = o.input.string();
  // The info and interval to_physical gives any table of this run.
  const auto empty = calib::to_physical({}, r.calibration, r.width, r.height, run);
  s.run = empty.info;
  r.trajectories.info = empty.info;
  r.trajectories.frame_interval_s = empty.frame_interval_s;
  s.detector = std::make_unique<imaging::Detector>(r.detect_params, &r.calibration.masks, o.threads);
  return s;
}

struct FrameCounts {
  std::int64_t frames = 0, detections = 0;
  std::int64_t first_frame = 0, last_frame = 0;
  std::chrono::steady_clock::duration read_time{}, detect_link_time{};
};

// Reads, detects and links every frame; `on_rows` gets each frame's linker
// rows (provisional) when given.
FrameCounts run_frames(Setup& s, const TrackOptions& o, const FrameCallback& on_frame, tracking::Linker& linker,
                       const std::function<void(std::int64_t, std::vector<PixelTrackPoint>)>& on_rows) {
  FrameCounts c;
  Progress progress("track", s.source->info().frame_count, "frames", !o.quiet);
  io::Frame frame;
  std::vector<PixelTrackPoint> rows;
  // Reading+decoding is timed apart from detection+linking (the on_frame
  // callback, overlays, and the writing of rows are in neither).
  using Clock = std::chrono::steady_clock;
  for (;;) {
    const auto t0 = Clock::now();
    if (!s.source->next(frame)) break;
    const auto t1 = Clock::now();
    auto dets = detect_and_link(*s.detector, linker, frame.image, frame.index, on_rows ? &rows : nullptr, s.link_radius);
    c.detect_link_time += Clock::now() - t1;
    c.read_time += t1 - t0;
    c.detections += static_cast<std::int64_t>(dets.detections.size());
    if (on_frame) on_frame(frame, dets);
    if (on_rows) on_rows(frame.index, std::move(rows));
    if (c.frames == 0) {
      c.first_frame = frame.index;
      // What the first frame decided (mode auto, fast): said once, kept in run.json.
      if (!o.quiet) {
        for (const auto& line : decision_lines(*s.detector)) std::fprintf(stderr, "detect: %s\n", line.c_str());
        if (s.link_radius == LinkRadius::from_beads && linker.tracks_started() > 0)
          std::fprintf(stderr, "link: search radius %.3g px (0.3 bead diameters; [link] search_radius_px sets it)\n",
                       linker.search_radius_px());
      }
    }
    c.last_frame = frame.index;
    progress.update(++c.frames);
  }
  progress.finish();
  s.link_params.search_radius_px = linker.search_radius_px();
  // Skipped frames are said, not only counted in run.json.
  for (const auto& k : s.source->skipped())
    std::fprintf(stderr, "warning: skipped frame %lld (%s): %s\n", static_cast<long long>(k.index), k.origin.c_str(),
                 k.reason.c_str());
  if (c.frames == 0) throw InputError(describe(o.input.string(), "no frames in the selected range"));
  return c;
}

// summary and parameters of r from the counts and the tally of the final rows.
void summarise(Setup& s, const TrackOptions& o, const FrameCounts& c, const detail::TrackTally& tally) {
  TrackResult& r = s.r;
  const auto& info = s.source->info();
  r.summary = {{"frames", c.frames},
               {"first_frame", c.first_frame},
               {"last_frame", c.last_frame},
               {"detections", c.detections},
               {"detections_per_frame", static_cast<double>(c.detections) / static_cast<double>(c.frames)},
               {"tracks", tally.tracks()},
               {"track_points", tally.points()},
               {"median_track_length_frames", tally.median_track_length()},  // null: no tracks
               {"fps_source", s.fps_source},
               {"on_bad_frame", io::to_string(o.on_bad_frame)},
               {"frames_skipped", s.source->skipped().size()},
               {"skipped_frames", skipped_json(s.source->skipped())},
               {"detect_mode", o.detect.mode.empty() ? r.config.get_string("detect.mode", "auto") : o.detect.mode},
               {"threads", o.threads},
               {"timing", timing_json(c.read_time, c.detect_link_time, c.frames)}};
  if (const auto a = imaging::to_json(s.detector->appearance()); !a.is_null()) r.summary["appearance"] = a;
  if (const auto g = s.detector->guided(); g.guided_frames > 0) r.summary["guided"] = imaging::to_json(g);
  if (const auto& d = s.detector->decisions(); !d.is_null()) r.summary["decided"] = d;
  r.summary["detect_method"] = imaging::to_string(s.detector->params().refinement);
  const bool radius_in_config = r.config.has("link.search_radius_px") || r.config.has("link.max_speed_mm_s");
  r.summary["link"] = {{"search_radius_px", s.link_params.search_radius_px},
                       {"search_radius_from", radius_in_config                         ? r.config.name()
                                              : s.link_radius == LinkRadius::from_beads ? "the bead radius (0.3 diameters)"
                                                                                        : "the default"}};
  r.summary["warnings"] = tally.warnings();
  for (const auto& w : r.summary["warnings"]) std::fprintf(stderr, "warning: %s\n", w.get<std::string>().c_str());
  r.parameters = {{"calibration", calib::to_json(r.calibration, r.width, r.height)},
                  {"run", to_json(s.run)},
                  {"config", r.config.to_json()},
                  {"config_file", r.config.name()},
                  {"input", {{"path", o.input.string()}, {"description", info.description}, {"kind", info.kind},
                             {"width_px", info.width}, {"height_px", info.height}, {"bit_depth", info.bit_depth}}},
                  {"tracking_summary", r.summary}};
}

io::H5mdOptions h5_options(const TrackResult& r) {
  io::H5mdOptions h5;
  h5.frame_interval_s = r.trajectories.frame_interval_s;
  h5.with_pixels = true;
  h5.box_mm = {r.width * r.calibration.mm_per_px, r.height * r.calibration.mm_per_px};
  return h5;
}

// tracks.csv and tracks.h5 written a frame at a time (the rows of one frame,
// final, sorted by particle), run.json and /parameters at the end.
class TrackFiles {
 public:
  TrackFiles(const OutputDir& out, const TrackResult& r)
      : out_(out), r_(r), csv_(out.file("tracks.csv"), true), h5_where_(out.file("tracks.h5").string()),
        h5_(out.file("tracks.h5"), h5_options(r)) {}

  void append(const PixelTracks& rows) {
    if (rows.empty()) return;  // the in-memory table has no row of such a frame either
    const auto t = calib::to_physical(rows, r_.calibration, r_.width, r_.height, RunInfo{});
    validate(t, h5_where_);  // what write_trajectories_h5 checks of a whole table
    csv_.append(rows, &t.points);
    h5_.append_frame(t.points.front().frame, t.points.front().time_s, t.points, &rows);
  }

  void close(const nlohmann::json& parameters) {
    h5_.set_parameters(parameters);
    h5_.close();
    csv_.commit();
    write_text_atomic(out_.file("run.json"), ptv::json_text(parameters, 2) + "\n");
  }

 private:
  const OutputDir& out_;
  const TrackResult& r_;
  io::TracksCsvWriter csv_;
  std::string h5_where_;
  io::H5mdWriter h5_;
};

}  // namespace

TrackResult track_footage(const TrackOptions& o, const FrameCallback& on_frame) {
  Setup s = prepare(o);
  tracking::Linker linker(s.link_params);
  const auto counts = run_frames(s, o, on_frame, linker, {});
  TrackResult& r = s.r;
  r.pixels = linker.finish();
  r.trajectories = calib::to_physical(r.pixels, r.calibration, r.width, r.height, s.run);
  detail::TrackTally tally;
  tally.add(r.pixels);
  summarise(s, o, counts, tally);
  return std::move(s.r);
}

void write_track_outputs(const TrackResult& r, const OutputDir& out) {
  io::write_tracks_csv(out.file("tracks.csv"), r.pixels, &r.trajectories);
  io::write_trajectories_h5(out.file("tracks.h5"), r.trajectories, &r.pixels, r.parameters, h5_options(r));
  write_text_atomic(out.file("run.json"), ptv::json_text(r.parameters, 2) + "\n");
}

TrackResult track_footage_to(const TrackOptions& o, const OutputDir& out, const FrameCallback& on_frame) {
  Setup s = prepare(o);
  TrackResult& r = s.r;
  tracking::Linker linker(s.link_params, tracking::TrackRows::streamed);
  tracking::FinalFrames final_frames(s.link_params.min_track_length);
  detail::TrackTally tally;
  TrackFiles files(out, r);
  const auto write_final = [&] {
    for (const auto& rows : final_frames.take_final()) {
      tally.add(rows);
      files.append(rows);
    }
  };
  auto& streaming = r.streaming;
  const auto counts = run_frames(s, o, on_frame, linker, [&](std::int64_t frame, std::vector<PixelTrackPoint> rows) {
    streaming.max_linker_rows = std::max(streaming.max_linker_rows, linker.rows_held());
    final_frames.add(frame, std::move(rows), linker.take_ended());
    write_final();
  });
  linker.finish();
  final_frames.finish(linker.take_ended());
  write_final();
  streaming.max_rows_waiting = final_frames.max_rows_waiting();
  streaming.max_frames_waiting = final_frames.max_frames_waiting();
  summarise(s, o, counts, tally);
  files.close(r.parameters);
  return std::move(s.r);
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
