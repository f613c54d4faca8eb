#include "ptv/pipeline/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/imaging/scale.hpp"
#include "ptv/pipeline/overlay.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::pipeline {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// A track is long when it has points in at least this share of the frames.
constexpr double kLongTrackShare = 0.8;
/// Candidates whose coverage is within this fraction of the best are ranked by jitter.
constexpr double kCoverageTolerance = 0.005;
/// Detections this confident make the radius and displacement scans.
constexpr double kScanMinQuality = 0.5;

double rel_std(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  if (mean <= 0) return 0;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1)) / mean;
}

double round_to(double v, double step) { return std::round(v / step) * step; }

// Residual sum of squares of a quadratic fitted to w equally spaced samples
// (t centred on the window), by the orthogonal polynomials 1, t, t^2 - mean(t^2).
double quadratic_residual_ss(const double* x, int w) {
  const double mid = 0.5 * (w - 1), mean_t2 = (static_cast<double>(w) * w - 1) / 12;
  double s0 = 0, s1 = 0, s2 = 0, n1 = 0, n2 = 0;
  for (int k = 0; k < w; ++k) {
    const double t = k - mid, q = t * t - mean_t2;
    s0 += x[k];
    s1 += x[k] * t;
    s2 += x[k] * q;
    n1 += t * t;
    n2 += q * q;
  }
  const double a = s0 / w, b = s1 / n1, c = s2 / n2;
  double ss = 0;
  for (int k = 0; k < w; ++k) {
    const double t = k - mid, r = x[k] - a - b * t - c * (t * t - mean_t2);
    ss += r * r;
  }
  return ss;
}

struct Evaluation {
  TuneCandidate candidate;
  imaging::DetectParams params;
  FrameDetections first;  // detections on the first frame
};

std::string candidate_label(const TuneCandidate& c) {
  return "method=" + c.method + " hough_param2=" + format_sig(c.hough_param2, 3) + " polarity=" + c.polarity +
         " outline_edge=" + c.outline_edge + (c.seed_from_previous ? " seed_from_previous" : "") + " radius_px=" +
         format_sig(c.r_min_px, 4) + ".." + format_sig(c.r_max_px, 4);
}

// Nearest other point's distance for each of `a` among `b` (brute force: a few
// thousand points at most here), skipping the same index when a == b.
std::vector<double> nearest_distances(const std::vector<Detection>& a, const std::vector<Detection>& b, bool same) {
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (same && i == j) continue;
      const double dx = a[i].x - b[j].x, dy = a[i].y - b[j].y;
      best = std::min(best, dx * dx + dy * dy);
    }
    if (std::isfinite(best)) out.push_back(std::sqrt(best));
  }
  return out;
}

std::vector<Detection> confident(const std::vector<Detection>& d) {
  std::vector<Detection> out;
  for (const auto& x : d)
    if (x.quality >= kScanMinQuality) out.push_back(x);
  return out;
}

// The radii of the disks the outline fit finds with confidence in one frame.
std::vector<double> confident_outline_radii(const io::Frame& frame, imaging::DetectParams p, const calib::Masks* masks) {
  p.refinement = imaging::Refinement::Outline;
  std::vector<double> radii;
  for (const auto& x : confident(imaging::detect(frame.image, frame.index, p, masks).detections)) radii.push_back(x.r);
  return radii;
}

// The index of the choice among `cands` (those with eligible[i]) by the rule:
// best coverage, then among those within kCoverageTolerance of it the lowest jitter.
std::size_t choose(const std::vector<TuneCandidate>& cands, const std::vector<bool>& eligible, std::string* reason) {
  double best_cov = -1;
  std::size_t best_cov_i = 0;
  for (std::size_t i = 0; i < cands.size(); ++i)
    if (eligible[i] && cands[i].scores.coverage > best_cov) {
      best_cov = cands[i].scores.coverage;
      best_cov_i = i;
    }
  const auto jitter = [&](std::size_t i) {
    const double j = cands[i].scores.jitter_px;
    return std::isfinite(j) ? j : std::numeric_limits<double>::infinity();
  };
  std::size_t chosen = best_cov_i;
  int close = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (!eligible[i] || cands[i].scores.coverage < (1 - kCoverageTolerance) * best_cov) continue;
    ++close;
    if (jitter(i) < jitter(chosen)) chosen = i;
  }
  if (reason) {
    const auto& c = cands[chosen].scores;
    std::ostringstream s;
    s << "coverage " << format_sig(c.coverage, 5) << " detections in long tracks per frame (best "
      << format_sig(best_cov, 5) << ", " << candidate_label(cands[best_cov_i]) << ")";
    if (close > 1)
      s << "; of the " << close << " candidates within " << format_sig(100 * kCoverageTolerance, 2)
        << " % of the best, the lowest jitter: " << format_sig(c.jitter_px, 3) << " px";
    else
      s << "; no other candidate within " << format_sig(100 * kCoverageTolerance, 2) << " % of it";
    s << " (detections/frame " << format_sig(c.detections_per_frame, 5) << ", relative std "
      << format_sig(c.detections_rel_std, 2) << ", long-track share " << format_sig(c.long_track_share, 4)
      << ", radius relative std " << format_sig(c.radius_rel_std, 2) << ")";
    *reason = s.str();
  }
  return chosen;
}

// The candidates, each detected and linked on every kept frame and scored (as
// track_footage does, with the previous frame's expected positions as seeds
// when seed_from_previous). The first, the settings as given, is scored for
// reference and never chosen.
class Tuner {
 public:
  Tuner(const TuneOptions& o, std::vector<io::Frame> frames, calib::Calibration cal, const tracking::LinkParams& lp)
      : o_(o), frames_(std::move(frames)), cal_(std::move(cal)), lp_(lp) {}

  void add_reference(const imaging::DetectParams& p, const tracking::LinkParams& given_link) {
    evals_.push_back(evaluate("as given", p, given_link));
    eligible_.push_back(false);
  }
  void add(const std::string& stage, const imaging::DetectParams& p) {
    evals_.push_back(evaluate(stage, p, lp_));
    eligible_.push_back(true);
  }
  std::vector<TuneCandidate> candidates() const {
    std::vector<TuneCandidate> c;
    for (const auto& e : evals_) c.push_back(e.candidate);
    return c;
  }
  // The best so far's settings (a copy: adding a candidate moves the evaluations).
  imaging::DetectParams best() const { return evals_[choose(candidates(), eligible_, nullptr)].params; }
  const Evaluation& evaluation(std::size_t i) const { return evals_[i]; }
  const std::vector<bool>& eligible() const { return eligible_; }
  void set_progress(Progress* p) { progress_ = p; }

 private:
  Evaluation evaluate(const std::string& stage, const imaging::DetectParams& p, const tracking::LinkParams& lp) {
    Evaluation e;
    e.params = p;
    auto& c = e.candidate;
    c.stage = stage;
    c.method = imaging::to_string(p.refinement);
    c.polarity = imaging::to_string(p.polarity);
    c.outline_edge = imaging::to_string(p.outline_edge);
    c.hough_param2 = p.hough_param2;
    c.seed_from_previous = p.seed_from_previous;
    c.r_min_px = p.r_min_px;
    c.r_max_px = p.r_max_px;
    const auto t0 = std::chrono::steady_clock::now();
    imaging::Detector detector(p, &cal_.masks);
    tracking::Linker linker(lp);
    std::vector<FrameDetections> dets;
    for (const auto& f : frames_) {
      dets.push_back(detect_and_link(detector, linker, f.image, f.index));
      if (progress_) progress_->update(++frames_done_);
    }
    const PixelTracks tracks = linker.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.scores = score_tracking(dets, tracks);
    c.scores.seconds_per_frame = seconds / static_cast<double>(frames_.size());
    e.first = dets.front();
    if (!o_.quiet)
      std::fprintf(stderr, "tune: %-60s %7.1f det/frame, long %.3f, jitter %.3f px (%.2f s/frame)\n",
                   (stage + ": " + candidate_label(c)).c_str(), c.scores.detections_per_frame, c.scores.long_track_share,
                   c.scores.jitter_px, c.scores.seconds_per_frame);
    return e;
  }

  const TuneOptions& o_;
  std::vector<io::Frame> frames_;
  calib::Calibration cal_;
  tracking::LinkParams lp_;  // the candidates' linking (the tuned search radius)
  std::vector<Evaluation> evals_;
  std::vector<bool> eligible_;
  Progress* progress_ = nullptr;
  std::int64_t frames_done_ = 0;
};

toml::table& subtable(toml::table& root, const char* name) {
  if (!root.contains(name) || !root[name].is_table()) root.insert_or_assign(name, toml::table{});
  return *root[name].as_table();
}

// Frames: read once, kept. Without --frames: the first kDefaultTuneFrames of
// the selection (fewer if the footage is short).
struct TuneFrames {
  std::vector<io::Frame> frames;
  std::string description;  // the source's
};

TuneFrames read_tune_frames(const TuneOptions& o, const Config& config) {
  TrackOptions to;
  to.input = o.input;
  to.config = config;
  to.channel = o.channel;
  to.frames = o.frames;
  to.on_bad_frame = o.on_bad_frame;
  auto fo = frame_options(to);
  const std::size_t limit = o.frames.empty() ? kDefaultTuneFrames : std::numeric_limits<std::size_t>::max();
  auto source = io::open_frames(o.input, fo);
  TuneFrames out;
  io::Frame f;
  while (out.frames.size() < limit && source->next(f)) {
    out.frames.push_back(f);
    f = io::Frame{};
  }
  if (static_cast<int>(out.frames.size()) < kMinTuneFrames) {
    const std::string what = "gives " + std::to_string(out.frames.size()) + " frame(s); ptv tune needs at least " +
                             std::to_string(kMinTuneFrames) + " (jitter is a quadratic fit over 5 to 7 frames)";
    if (!o.frames.empty()) throw ConfigError(describe(option("frames"), "'" + o.frames + "' " + what));
    throw InputError(describe(o.input.string(), what));
  }
  out.description = source->info().description;
  return out;
}

// What the radius stage hands on.
struct RadiusFound {
  double median_px = 0;               // of the confident disks' radii
  std::array<double, 2> scan_px{};    // the range they were measured in
};

// Stage 1: the radius range from the first frame, into r (r_min_px, r_max_px,
// radius_scan) and `base` (its range; the candidates are settings as written:
// nothing decided again by the detector).
RadiusFound tune_radius_range(const TuneOptions& o, const Config& config, const io::Frame& first,
                              imaging::DetectParams& base, TuneResult& r) {
  DetectOverrides scan_overrides;
  scan_overrides.radius_px = o.radius_px;
  if (o.radius_px) base = detection_params(config, r.calibration, scan_overrides);
  // The radius given explicitly (--radius-px, detect.radius_px) is scanned
  // alone; otherwise the calibration's bead size is the first guess, and the
  // footage overrules it when another scale holds many more disks of one size.
  const bool radius_given = o.radius_px || config.has("detect.radius_px");
  imaging::RadiusScan scan;
  std::vector<double> radii;
  if (radius_given) {
    radii = confident_outline_radii(first, base, &r.calibration.masks);
  } else {
    scan = imaging::scan_radius(first.image, first.index, base, &r.calibration.masks, true);
    if (scan.enough) radii = scan.best().radii;
  }
  RadiusFound found;
  found.scan_px = radius_given ? std::array<double, 2>{base.r_min_px, base.r_max_px}
                               : std::array<double, 2>{scan.best().r_min_px, scan.best().r_max_px};
  if (radii.size() < 3)
    throw InputError(describe(o.input.string(), "tune found " + std::to_string(radii.size()) +
                                                    " confident disks in frame " + std::to_string(first.index) +
                                                    " (give the bead size: `diameter_mm` and `mm_per_px`, or detect.radius_px)"));
  found.median_px = median(radii);
  const std::array<double, 2> range = imaging::radius_range_of(radii);
  r.r_min_px = range[0];
  r.r_max_px = range[1];
  r.radius_scan = radius_given ? nlohmann::json{{"radius_given", true}} : imaging::to_json(scan);
  r.radius_scan["median_radius_px"] = found.median_px;
  r.radius_scan["p05_radius_px"] = quantile(radii, 0.05);
  r.radius_scan["p95_radius_px"] = quantile(radii, 0.95);
  r.radius_scan["range_rule"] = "[min(p05 / 1.1, 0.87 median), max(p95 * 1.1, 1.15 median)] of the confident radii";
  if (!o.quiet && !radius_given) std::fprintf(stderr, "tune: %s\n", scan.reason.c_str());
  base.r_min_px = r.r_min_px;
  base.r_max_px = r.r_max_px;
  base.choose_radius = base.choose_refinement = false;
  if (!o.quiet)
    std::fprintf(stderr, "tune: radius range %.1f..%.1f px (median %.2f px over %zu disks in frame %lld)\n", r.r_min_px,
                 r.r_max_px, found.median_px, radii.size(), static_cast<long long>(first.index));
  return found;
}

// Stage 2: the link search radius from the displacement to the nearest
// detection in the next frame, into r (search_radius_px, link_scan).
void tune_search_radius(const TuneOptions& o, const std::vector<io::Frame>& frames, const imaging::DetectParams& base,
                        double median_radius_px, TuneResult& r) {
  imaging::DetectParams p = base;
  p.refinement = imaging::Refinement::Outline;
  std::vector<std::vector<Detection>> d;
  for (const auto& fr : frames)
    d.push_back(confident(imaging::detect(fr.image, fr.index, p, &r.calibration.masks).detections));
  const double spacing = median(nearest_distances(d.front(), d.front(), true));
  std::vector<double> disp;
  for (std::size_t k = 0; k + 1 < d.size(); ++k)
    for (double x : nearest_distances(d[k], d[k + 1], false))
      if (!std::isfinite(spacing) || x < 0.5 * spacing) disp.push_back(x);
  const double p95 = disp.empty() ? 0 : quantile(disp, 0.95), diameter = 2 * median_radius_px;
  double radius = std::max(3 * p95, 0.3 * diameter);
  if (std::isfinite(spacing)) radius = std::min(radius, 0.45 * spacing);
  r.search_radius_px = round_to(std::max(radius, 1.0), 0.25);
  r.link_scan = {{"median_displacement_px", json_or_null(median(disp))},
                 {"p95_displacement_px", json_or_null(p95)},
                 {"median_neighbour_spacing_px", json_or_null(spacing)},
                 {"rule", "max(3 p95 displacement, 0.3 d), at most 0.45 of the median neighbour spacing"}};
  if (!o.quiet)
    std::fprintf(stderr, "tune: link search radius %.1f px (displacement p95 %.3f px, neighbour spacing %.2f px)\n",
                 r.search_radius_px, p95, spacing);
}

// The methods of the Hough grid: all but model (tried last, once).
std::vector<std::string> grid_methods(const TuneOptions& o) {
  std::vector<std::string> out;
  for (const auto& m : o.methods)
    if (m != "model") out.push_back(m);
  return out;
}

bool tries_model(const TuneOptions& o) { return std::find(o.methods.begin(), o.methods.end(), "model") != o.methods.end(); }

// Stage 3a: each method with each hough_param2 (outline, when model is the only method asked for).
void add_method_grid(Tuner& tuner, const TuneOptions& o, const imaging::DetectParams& base) {
  const std::vector<std::string> methods = grid_methods(o);
  for (const auto& m : methods)
    for (double p2 : o.hough_param2) {
      imaging::DetectParams p = base;
      p.refinement = imaging::parse_refinement(m, "tune method");
      p.hough_param2 = p2;
      tuner.add("method x hough_param2", p);
    }
  if (methods.empty()) {
    imaging::DetectParams p = base;
    p.refinement = imaging::Refinement::Outline;
    tuner.add("method x hough_param2", p);
  }
}

// Stage 3b: the best so far with each explicit polarity and outline edge.
void add_polarities_and_edges(Tuner& tuner, const io::Frame& first, const calib::Masks* masks,
                              const std::array<double, 2>& scan_px) {
  const imaging::DetectParams best = tuner.best();
  for (auto pol : {imaging::Polarity::DarkOnBright, imaging::Polarity::BrightOnDark}) {
    imaging::DetectParams p = best;
    p.polarity = pol;
    tuner.add("polarity", p);
  }
  for (auto edge : {imaging::OutlineEdge::Rising, imaging::OutlineEdge::Falling}) {
    // Another edge is another outline (a rim's inner or outer edge): its
    // radius range is measured again, as the first one was, and joined to it.
    imaging::DetectParams p = best;
    p.outline_edge = edge;
    p.r_min_px = scan_px[0];
    p.r_max_px = scan_px[1];
    const std::vector<double> rs = confident_outline_radii(first, p, masks);
    p = best;
    p.outline_edge = edge;
    // The union with the first range: the new edge may fit some disks only.
    if (rs.size() >= 3) {
      const std::array<double, 2> range = imaging::radius_range_of(rs);
      p.r_min_px = std::min(best.r_min_px, range[0]);
      p.r_max_px = std::max(best.r_max_px, range[1]);
    }
    tuner.add("outline edge", p);
  }
}

// Stage 3c: the best so far with seeds from the previous frame's tracks (a
// disk whose Hough vote drops in one frame is refined from where its track
// expects it), and with a radius range 10 % wider each way (the scan's outline
// edge may not be the one chosen).
void add_sequence_variants(Tuner& tuner) {
  const imaging::DetectParams best = tuner.best();
  imaging::DetectParams p = best;
  p.seed_from_previous = !best.seed_from_previous;
  tuner.add("seed from previous", p);
  p = best;
  p.r_min_px = round_to(best.r_min_px / 1.1, 0.25);
  p.r_max_px = round_to(best.r_max_px * 1.1, 0.25);
  tuner.add("radius range", p);
}

// Stage 3: the candidates, linked with the tuned search radius, scored on every frame.
Tuner score_candidates(const TuneOptions& o, const std::vector<io::Frame>& frames, const Config& config,
                       const TuneResult& r, const imaging::DetectParams& base, const tracking::LinkParams& given_link,
                       const std::array<double, 2>& scan_px) {
  tracking::LinkParams lp = given_link;
  lp.search_radius_px = r.search_radius_px;
  const bool with_model = tries_model(o);
  const std::int64_t evaluations = 1 + static_cast<std::int64_t>(grid_methods(o).size() * o.hough_param2.size()) +
                                   (o.try_polarity ? 4 : 0) + (o.try_sequence ? 2 : 0) + (with_model ? 1 : 0);
  Tuner tuner(o, frames, r.calibration, lp);
  Progress progress("tune", evaluations * static_cast<std::int64_t>(frames.size()), "frames", !o.quiet);
  tuner.set_progress(&progress);
  tuner.add_reference(detection_params(config, r.calibration), given_link);
  add_method_grid(tuner, o, base);
  if (o.try_polarity) add_polarities_and_edges(tuner, frames.front(), &r.calibration.masks, scan_px);
  if (o.try_sequence) add_sequence_variants(tuner);
  if (with_model) {
    imaging::DetectParams p = tuner.best();
    p.refinement = imaging::Refinement::Model;
    tuner.add("model", p);
  }
  progress.finish();
  tuner.set_progress(nullptr);
  return tuner;
}

// config.toml: the base config with the chosen keys (r's radius range and
// search radius), headed by where they came from.
std::string chosen_config_toml(const TuneOptions& o, const Config& config, const Evaluation& chosen,
                               const TuneResult& r) {
  toml::table table = config.table();
  auto& detect = subtable(table, "detect");
  toml::array range;
  range.push_back(r.r_min_px);
  range.push_back(r.r_max_px);
  detect.insert_or_assign("radius_px", std::move(range));
  detect.insert_or_assign("method", imaging::to_string(chosen.params.refinement));
  detect.insert_or_assign("polarity", imaging::to_string(chosen.params.polarity));
  detect.insert_or_assign("outline_edge", imaging::to_string(chosen.params.outline_edge));
  detect.insert_or_assign("hough_param2", chosen.params.hough_param2);
  detect.insert_or_assign("seed_from_previous", chosen.params.seed_from_previous);
  detect.erase("radius_tolerance");  // radius_px is explicit now
  subtable(table, "link").insert_or_assign("search_radius_px", r.search_radius_px);
  std::ostringstream toml_text;
  toml_text << "# Written by ptv tune from " << o.input.string() << ", frames " << r.frame_indices.front() << ".."
            << r.frame_indices.back() << " (" << r.frame_indices.size()
            << "); the candidates and the choice are in tune.json.\n"
            << "# Chosen: " << candidate_label(chosen.candidate) << ", radius_px " << format_sig(r.r_min_px, 4) << ".."
            << format_sig(r.r_max_px, 4) << ", link search radius " << format_sig(r.search_radius_px, 4) << " px.\n"
            << "#   ptv track " << o.input.string() << " --config config.toml -o OUT\n\n"
            << toml::toml_formatter{table} << "\n";
  return toml_text.str();
}

nlohmann::json tune_parameters(const TuneOptions& o, const Config& config, const TuneResult& r,
                               const std::string& description, int width, int height) {
  return {{"input", {{"path", o.input.string()}, {"description", description}, {"width_px", width},
                     {"height_px", height}}},
          {"frames", r.frame_indices},
          {"calibration", calib::to_json(r.calibration, width, height)},
          {"config_file", config.name()},
          {"config", config.to_json()},
          {"hough_param2_tried", o.hough_param2},
          {"methods_tried", o.methods}};
}

}  // namespace

TuneScores score_tracking(const std::vector<FrameDetections>& frames, const PixelTracks& tracks) {
  TuneScores s;
  const std::size_t n = frames.size();
  if (n == 0) return s;
  std::vector<double> counts, radii;
  std::map<std::int64_t, std::size_t> position;  // frame number -> position in `frames`
  for (std::size_t k = 0; k < n; ++k) {
    counts.push_back(static_cast<double>(frames[k].detections.size()));
    for (const auto& d : frames[k].detections) radii.push_back(d.r);
    position[frames[k].frame] = k;
  }
  double total = 0;
  for (double c : counts) total += c;
  s.detections_per_frame = total / static_cast<double>(n);
  s.detections_rel_std = rel_std(counts);
  s.radius_rel_std = rel_std(radii);

  std::map<std::int64_t, std::vector<const PixelTrackPoint*>> by_id;
  for (const auto& p : tracks) by_id[p.particle].push_back(&p);
  const auto long_min = static_cast<std::size_t>(std::ceil(kLongTrackShare * static_cast<double>(n) - 1e-9));
  std::size_t in_long = 0;
  std::vector<double> track_rms;
  for (auto& [id, pts] : by_id) {
    if (pts.size() < long_min) continue;
    in_long += pts.size();
    // Positions by frame position; windows of w consecutive frames all present
    // (w = 7, or all the frames when there are 5 or 6).
    std::vector<const PixelTrackPoint*> at(n, nullptr);
    for (const auto* p : pts)
      if (auto it = position.find(p->frame); it != position.end()) at[it->second] = p;
    const int w = static_cast<int>(std::min<std::size_t>(kJitterWindowFrames, n));
    double ss = 0;
    std::size_t m = 0;
    for (std::size_t k = 0; k + static_cast<std::size_t>(w) <= n; ++k) {
      double x[kJitterWindowFrames], y[kJitterWindowFrames];
      bool full = true;
      for (int j = 0; j < w && full; ++j) {
        if (!at[k + static_cast<std::size_t>(j)]) full = false;
        else {
          x[j] = at[k + static_cast<std::size_t>(j)]->x;
          y[j] = at[k + static_cast<std::size_t>(j)]->y;
        }
      }
      if (!full) continue;
      // Normalised by the residual's degrees of freedom (w - 3 per coordinate),
      // so windows of 5, 6 and 7 frames measure the same noise.
      ss += (quadratic_residual_ss(x, w) + quadratic_residual_ss(y, w)) * w / (w - 3.0);
      m += static_cast<std::size_t>(w);
    }
    if (m > 0) track_rms.push_back(std::sqrt(ss / static_cast<double>(m)));
  }
  s.long_track_share = total > 0 ? static_cast<double>(in_long) / total : 0;
  s.long_per_frame = static_cast<double>(in_long) / static_cast<double>(n);
  s.coverage = s.long_per_frame * (1 - std::min(1.0, s.detections_rel_std));
  s.jitter_px = track_rms.empty() ? kNaN : median(track_rms);
  return s;
}

nlohmann::json TuneCandidate::to_json() const {
  return {{"stage", stage},
          {"settings",
           {{"method", method}, {"polarity", polarity}, {"outline_edge", outline_edge}, {"hough_param2", hough_param2},
            {"seed_from_previous", seed_from_previous}, {"radius_px", {r_min_px, r_max_px}}}},
          {"scores",
           {{"detections_per_frame", scores.detections_per_frame},
            {"detections_rel_std", scores.detections_rel_std},
            {"long_track_share", scores.long_track_share},
            {"long_track_detections_per_frame", scores.long_per_frame},
            {"coverage", scores.coverage},
            {"jitter_px", json_or_null(scores.jitter_px)},
            {"radius_rel_std", scores.radius_rel_std},
            {"seconds_per_frame", scores.seconds_per_frame}}}};
}

TuneResult tune(const TuneOptions& o) {
  TuneResult r;
  Config config = o.config;
  r.calibration = calib::apply(calib::load_calibration(config), o.calibration);
  config.reject_unknown_keys(config_keys());
  if (o.methods.empty()) throw ConfigError("tune: no refinement method to try");
  if (o.hough_param2.empty()) throw ConfigError("tune: no hough_param2 to try");
  for (const auto& m : o.methods) imaging::parse_refinement(m, "tune method");

  const TuneFrames read = read_tune_frames(o, config);
  const std::vector<io::Frame>& frames = read.frames;
  for (const auto& fr : frames) r.frame_indices.push_back(fr.index);
  const int width = frames.front().image.cols, height = frames.front().image.rows;

  imaging::DetectParams base = detection_params(config, r.calibration);
  const tracking::LinkParams given_link = tracking::link_params(config, r.calibration);
  if (!o.quiet) std::fprintf(stderr, "tune: %s, %zu frames\n", read.description.c_str(), frames.size());

  const RadiusFound radius = tune_radius_range(o, config, frames.front(), base, r);
  tune_search_radius(o, frames, base, radius.median_px, r);
  const Tuner tuner = score_candidates(o, frames, config, r, base, given_link, radius.scan_px);

  r.candidates = tuner.candidates();
  r.chosen = choose(r.candidates, tuner.eligible(), &r.reason);
  const Evaluation& chosen = tuner.evaluation(r.chosen);
  r.chosen_params = chosen.params;
  r.first_frame = frames.front();
  r.first_detections = chosen.first;
  r.r_min_px = chosen.params.r_min_px;
  r.r_max_px = chosen.params.r_max_px;
  r.config_toml = chosen_config_toml(o, config, chosen, r);
  // What is written must read back as a config ptv track accepts.
  Config::parse(r.config_toml, "tune config.toml").reject_unknown_keys(config_keys());
  r.parameters = tune_parameters(o, config, r, read.description, width, height);
  return r;
}

void write_tune_outputs(const TuneResult& r, const OutputDir& out) {
  write_text_atomic(out.file("config.toml"), r.config_toml);
  nlohmann::json cands = nlohmann::json::array();
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    auto c = r.candidates[i].to_json();
    c["index"] = i;
    cands.push_back(std::move(c));
  }
  nlohmann::json j = {
      {"candidates", cands},
      {"chosen", r.chosen},
      {"chosen_settings", r.candidates[r.chosen].to_json()["settings"]},
      {"reason", r.reason},
      {"radius_px", {r.r_min_px, r.r_max_px}},
      {"radius_scan", r.radius_scan},
      {"search_radius_px", r.search_radius_px},
      {"link_scan", r.link_scan},
      {"selection_rule",
       "coverage = detections in tracks with points in >= 80 % of the frames, per frame, times (1 - relative std of "
       "the per-frame count); of the candidates within 0.5 % of the best coverage, the lowest jitter (median over "
       "long tracks of the RMS residual of quadratic fits over 7-frame windows, 2D, px). Candidate 0 (as given) is "
       "scored for reference and never chosen."},
      {"parameters", r.parameters}};
  write_text_atomic(out.file("tune.json"), j.dump(2) + "\n");
  char name[64];
  std::snprintf(name, sizeof name, "overlay_%06lld.png", static_cast<long long>(r.first_frame.index));
  write_overlay(out.file(name), r.first_frame.image, r.first_detections.detections);
}

std::string describe_tune(const TuneResult& r) {
  std::ostringstream s;
  char line[320];
  std::snprintf(line, sizeof line, "%3s %-21s %-8s %-14s %-7s %5s %4s %-13s %9s %7s %6s %9s %9s %7s %7s\n", "#", "stage",
                "method", "polarity", "edge", "p2", "seed", "radius_px", "det/frame", "rel.std", "long", "coverage",
                "jitter_px", "r.std", "s/frame");
  s << line;
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    const auto& c = r.candidates[i];
    const std::string range = format_sig(c.r_min_px, 4) + ".." + format_sig(c.r_max_px, 4);
    std::snprintf(line, sizeof line, "%3zu %-21s %-8s %-14s %-7s %5.3g %4s %-13s %9.1f %7.4f %6.3f %9.1f %9.4f %7.4f %7.2f%s\n",
                  i, c.stage.c_str(), c.method.c_str(), c.polarity.c_str(), c.outline_edge.c_str(), c.hough_param2,
                  c.seed_from_previous ? "yes" : "no", range.c_str(), c.scores.detections_per_frame,
                  c.scores.detections_rel_std, c.scores.long_track_share, c.scores.coverage, c.scores.jitter_px,
                  c.scores.radius_rel_std, c.scores.seconds_per_frame, i == r.chosen ? "  <- chosen" : "");
    s << line;
  }
  s << "radius_px " << format_sig(r.r_min_px, 4) << ".." << format_sig(r.r_max_px, 4) << ", link search radius "
    << format_sig(r.search_radius_px, 4) << " px\n"
    << "chosen #" << r.chosen << ": " << r.reason;
  return s.str();
}

}  // namespace ptv::pipeline
