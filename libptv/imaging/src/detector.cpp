#include "ptv/imaging/detector.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <opencv2/imgproc.hpp>

#include "guided.hpp"
#include "internal.hpp"
#include "model.hpp"
#include "ptv/core/error.hpp"
#include "ptv/imaging/scale.hpp"

namespace ptv::imaging {

Detector::Detector(const DetectParams& params, const calib::Masks* masks, int threads)
    : params_(params),
      masks_(masks),
      appearance_(std::make_unique<detail::Appearance>()),
      guided_(std::make_unique<detail::GuidedState>()) {
  validate(params_);
  if (threads < 1)
    throw ConfigError(describe("imaging::Detector", "threads must be >= 1, got " + std::to_string(threads)));
  if (threads > 1) guided_->pool = std::make_unique<ThreadPool>(threads, "track-guided detection");
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

FrameDetections Detector::detect(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& extra_seeds) {
  if (!decided_) decide(image, frame);
  if (params_.refinement != Refinement::Model) return imaging::detect(image, frame, params_, masks_, extra_seeds);
  return detect_with_model(image, frame, extra_seeds, nullptr);
}

FrameDetections Detector::detect_with_model(const cv::Mat& image, std::int64_t frame,
                                            const std::vector<Detection>& extra_seeds, cv::Mat* prepared_fit) {
  if (params_.model_relearn_frames > 0 && frames_since_learning_ >= params_.model_relearn_frames) {
    *appearance_ = detail::Appearance{};
    frames_since_learning_ = 0;
  }
  const bool had = !appearance_->empty();
  FrameDetections d =
      detail::detect_model(image, frame, params_, masks_, extra_seeds, appearance_.get(), prepared_fit);
  if (!had && !appearance_->empty()) learned_on_ = frame;
  if (!appearance_->empty()) ++frames_since_learning_;
  return d;
}

FrameDetections Detector::detect_guided(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& expected) {
  if (!decided_) decide(image, frame);
  const std::vector<Detection> none;
  const std::vector<Detection>& seeds = params_.seed_from_previous ? expected : none;
  if (model_guided_frames()) return detect_model_guided(image, frame, expected, seeds);
  if (!guided_frames()) return detect(image, frame, seeds);
  detail::GuidedState& s = *guided_;
  const bool full = !s.ready || s.force_full || expected.empty() || s.frames_since_full + 1 >= params_.full_detect_every;
  if (!full) {
    ++s.frames_since_full;
    return detail::to_frame_detections(detail::detect_guided_frame(image, expected, params_, s), frame, masks_);
  }
  const auto t0 = std::chrono::steady_clock::now();
  detail::OutlineStage stage = detail::outline_stage(detail::prepare(image, params_), params_, seeds);
  detail::learn_guided(image, stage, params_, s);
  ++s.report.full_frames;
  s.report.full_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return detail::to_frame_detections(stage.accepted, frame, masks_);
}

FrameDetections Detector::detect_model_guided(const cv::Mat& image, std::int64_t frame,
                                              const std::vector<Detection>& expected,
                                              const std::vector<Detection>& seeds) {
  detail::GuidedState& s = *guided_;
  const bool relearn_due = params_.model_relearn_frames > 0 && frames_since_learning_ >= params_.model_relearn_frames;
  const bool full = appearance_->empty() || relearn_due || s.force_full || expected.empty() ||
                    s.frames_since_full + 1 >= params_.full_detect_every;
  if (!full) {
    ++s.frames_since_full;
    ++frames_since_learning_;
    return detail::to_frame_detections(detail::detect_model_guided(image, expected, params_, *appearance_, s), frame,
                                       masks_);
  }
  const auto t0 = std::chrono::steady_clock::now();
  cv::Mat fitted;  // the full detection's prepared image: what its particles leave unexplained is remembered
  FrameDetections d = detect_with_model(image, frame, seeds, &fitted);
  detail::remember_unexplained(fitted, d.detections, *appearance_, s);
  s.frames_since_full = 0;
  s.force_full = false;
  ++s.report.full_frames;
  s.report.full_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

namespace {

/// The model is chosen when it finds this many more disks than the outline
/// (relative, and at least kMoreDisksMin) ...
constexpr double kMoreDisksFrac = 0.005;
constexpr std::size_t kMoreDisksMin = 3;
/// ... or places the disks both find differently by more than this, rms px:
/// the two fits see the same particles, and where they disagree the outline is
/// the one misled (touching disks, soft edges, shading), since the model fits
/// the whole particle image.
constexpr double kMaxRmsDifferencePx = 0.1;
/// ... but less than this many radii: further apart, the two fit different
/// things (a ring's inner and outer edge), and neither is evidence for the other.
constexpr double kMaxShiftRadii = 0.05;
/// ... and for the shaded (front-lit) model: there the outline follows the lit
/// side of the rim, off the centre by a share of r that grows with the light's
/// obliqueness and with noise (independent front-lit steel, r = 12.2 px: 0.47 px
/// rms clean, 0.67 px with 6 DN of noise, the outline's bias (-0.12, -0.45) px).
constexpr double kMaxShiftRadiiShaded = 0.1;
/// The model is not tried on larger disks: its cost grows as r^2 (a front-lit
/// r = 73 px photo took 10 min to learn), and the outline is sub-pixel there.
constexpr double kMaxModelRadiusPx = 32;
/// Frames tried before the decisions are given up (settings as given).
constexpr int kDecideFrames = 20;

struct Agreement {
  std::size_t matched = 0;
  double rms_px = 0;
};

// Each of `a` matched to its nearest of `b` within half a radius (brute force
// over a grid of cells one radius wide).
Agreement agreement(const std::vector<Detection>& a, const std::vector<Detection>& b, double r) {
  Agreement out;
  if (a.empty() || b.empty() || !(r > 0)) return out;
  std::map<std::pair<long, long>, std::vector<const Detection*>> grid;
  for (const auto& d : b) grid[{std::lround(d.x / r), std::lround(d.y / r)}].push_back(&d);
  double ss = 0;
  for (const auto& d : a) {
    const long cx = std::lround(d.x / r), cy = std::lround(d.y / r);
    double best = 0.25 * r * r;
    bool found = false;
    for (long i = cx - 1; i <= cx + 1; ++i)
      for (long j = cy - 1; j <= cy + 1; ++j) {
        const auto it = grid.find({i, j});
        if (it == grid.end()) continue;
        for (const Detection* e : it->second) {
          const double d2 = (e->x - d.x) * (e->x - d.x) + (e->y - d.y) * (e->y - d.y);
          if (d2 < best) {
            best = d2;
            found = true;
          }
        }
      }
    if (!found) continue;
    ++out.matched;
    ss += best;
  }
  out.rms_px = out.matched ? std::sqrt(ss / static_cast<double>(out.matched)) : 0;
  return out;
}

/// The outline's disks explain the frame when less than this share of its
/// particle-like pixels lies outside them; only then is the model not tried.
constexpr double kMaxUnexplainedShare = 0.03;

struct Unexplained {
  double share = 0;      ///< particle-like pixels no detected disk covers / all particle-like pixels
  bool bright = false;   ///< the particles are brighter than the background
};

// Otsu's threshold of the frame at half resolution separates particle-like
// pixels from the background, on the side where the detected centres lie;
// each detected disk covers its pixels (1.5 px beyond its radius). Slivers
// (gaps along the outlines) are eroded away.
Unexplained unexplained(const cv::Mat& image, const std::vector<Detection>& dets) {
  Unexplained u;
  if (dets.empty()) return u;
  cv::Mat half, half8, like, covered;
  cv::resize(image, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::normalize(half, half8, 0, 255, cv::NORM_MINMAX, CV_8U);
  const double t = cv::threshold(half8, like, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::size_t above = 0;
  for (const auto& d : dets) {
    const int i = std::clamp(static_cast<int>(std::lround(0.5 * d.y)), 0, half8.rows - 1),
              j = std::clamp(static_cast<int>(std::lround(0.5 * d.x)), 0, half8.cols - 1);
    above += half8.at<std::uint8_t>(i, j) > t;
  }
  u.bright = 2 * above > dets.size();
  if (!u.bright) cv::bitwise_not(like, like);
  covered = cv::Mat::zeros(like.size(), CV_8U);
  for (const auto& d : dets)
    cv::circle(covered, cv::Point2d(0.5 * d.x, 0.5 * d.y), static_cast<int>(std::ceil(0.5 * (d.r + 1.5))),
               cv::Scalar(255), cv::FILLED);
  const double total = cv::countNonZero(like);
  like.setTo(0, covered);
  cv::erode(like, like, cv::Mat());
  u.share = total > 0 ? cv::countNonZero(like) / total : 0;
  return u;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char line[300];
  std::snprintf(line, sizeof line, fmt, a, b, c, d);
  return line;
}

// What decide() weighs between the two fits on its frame.
struct FitComparison {
  double r_nominal = 0;          ///< px, the middle of the radius range
  bool model_tried = false;
  bool learned = false;          ///< the model learned an appearance
  bool shaded = false;           ///< ... the shaded (front-lit) one
  Unexplained unexplained;       ///< by the outline's disks
  std::size_t outline_disks = 0, model_disks = 0;
  Agreement agreement;           ///< of the disks both find
};

// Model or outline, and why (one line): the model where it finds more disks,
// or places the same ones differently but not so far that it fits another thing.
bool prefer_model(const FitComparison& c, std::string& reason) {
  const Unexplained& u = c.unexplained;
  const Agreement& ag = c.agreement;
  const double no = static_cast<double>(c.outline_disks), nm = static_cast<double>(c.model_disks);
  const std::size_t more = std::max(kMoreDisksMin, static_cast<std::size_t>(kMoreDisksFrac * no));
  const double max_shift_px = (c.shaded ? kMaxShiftRadiiShaded : kMaxShiftRadii) * c.r_nominal;
  if (c.r_nominal > kMaxModelRadiusPx) {
    reason = format("outline: disks of r = %.3g px are too large for the model (tried up to %.3g px)", c.r_nominal,
                    kMaxModelRadiusPx);
  } else if (!c.model_tried) {
    reason = format("outline: its disks explain the frame (%.2g %% of the particle-like pixels outside them; the "
                    "model is tried above %.2g %%)",
                    100 * u.share, 100 * kMaxUnexplainedShare);
    if (u.bright) reason += "; bright particles, but mode fast does not try the shaded model";
  } else if (!c.learned) {
    reason = "outline: no appearance could be learned (too few confident disks)";
  } else if (c.model_disks >= c.outline_disks + more) {
    reason = format("model: it finds %.0f disks where the outline finds %.0f", nm, no);
    return true;
  } else if (ag.rms_px > kMaxRmsDifferencePx && ag.rms_px < max_shift_px) {
    reason = format("model: it places the %.0f disks both find %.3g px rms from the outline's (more than %.2g px)",
                    static_cast<double>(ag.matched), ag.rms_px, kMaxRmsDifferencePx);
    return true;
  } else if (ag.rms_px >= max_shift_px) {
    reason = format("outline: the model places the %.0f disks both find %.3g px rms from the outline's, too far "
                    "to be the same outline (the two fit different things; give `method` to choose)",
                    static_cast<double>(ag.matched), ag.rms_px);
  } else {
    reason = format("outline: the model finds %.0f disks to its %.0f and places them within %.3g px rms", nm, no,
                    ag.rms_px);
  }
  return false;
}

// The refinement decide() chooses on this frame, with its decision record and
// line (p.refinement set; `learned` keeps the model's appearance if chosen).
// False when the frame has too few disks to decide on and it is not the last try.
bool choose_refinement(const cv::Mat& image, std::int64_t frame, const calib::Masks* masks, bool last_try,
                       DetectParams& p, detail::Appearance& learned, nlohmann::json& decision, std::string& line) {
  // Both fits on this frame; the model's appearance, if chosen, is kept.
  DetectParams po = p, pm = p;
  po.refinement = Refinement::Outline;
  pm.refinement = Refinement::Model;
  const FrameDetections outline = imaging::detect(image, frame, po, masks);
  if (outline.detections.size() < 10 && !last_try) return false;
  // The model is tried only where the outline leaves particle-like pixels
  // unexplained (missed disks: crystals, soft edges) or the particles are
  // bright (front-lit steel, whose outline a rim or a highlight can bias).
  FitComparison c;
  c.unexplained = unexplained(image, outline.detections);
  c.r_nominal = 0.5 * (p.r_min_px + p.r_max_px);
  c.model_tried = c.r_nominal <= kMaxModelRadiusPx &&
                  (c.unexplained.share > kMaxUnexplainedShare || (c.unexplained.bright && p.choose_shaded_model));
  FrameDetections model;
  if (c.model_tried) model = detail::detect_model(image, frame, pm, masks, {}, &learned);
  c.learned = !learned.empty();
  c.shaded = learned.has_shaded;
  c.outline_disks = outline.detections.size();
  c.model_disks = model.detections.size();
  c.agreement = agreement(outline.detections, model.detections, 0.5 * (p.r_min_px + p.r_max_px));
  std::string reason;
  const bool use_model = prefer_model(c, reason);
  p.refinement = use_model ? Refinement::Model : Refinement::Outline;
  if (!use_model) learned = detail::Appearance{};
  decision = {{"chosen", to_string(p.refinement)},
              {"unexplained_share", c.unexplained.share},
              {"model_tried", c.model_tried},
              {"outline_detections", c.outline_disks},
              {"model_detections", c.model_disks},
              {"matched", c.agreement.matched},
              {"rms_difference_px", c.agreement.rms_px},
              {"reason", reason}};
  line = "method: " + reason;
  return true;
}

}  // namespace

void Detector::decide(const cv::Mat& image, std::int64_t frame) {
  if (!params_.choose_radius && !params_.choose_refinement) {
    decided_ = true;
    return;
  }
  // A frame with too few disks (an empty silo, a dark frame) decides nothing:
  // it is detected with the settings as given and the next one tries again,
  // up to kDecideFrames frames.
  const bool last_try = ++decide_tries_ >= kDecideFrames;
  nlohmann::json decisions = nlohmann::json::object();
  nlohmann::json lines = nlohmann::json::array();
  DetectParams p = params_;
  if (p.choose_radius) {
    const RadiusScan scan = scan_radius(image, frame, p, masks_, true);
    if (!scan.enough && !last_try) return;
    p.r_min_px = scan.r_min_px;
    p.r_max_px = scan.r_max_px;
    decisions["radius"] = to_json(scan);
    lines.push_back("radius: " + scan.reason);
  }
  detail::Appearance learned;
  if (p.choose_refinement) {
    std::string line;
    if (!choose_refinement(image, frame, masks_, last_try, p, learned, decisions["refinement"], line)) return;
    lines.push_back(line);
  }
  decided_ = true;
  params_ = p;
  if (!learned.empty()) {
    *appearance_ = std::move(learned);
    learned_on_ = frame;
    frames_since_learning_ = 0;
  }
  decisions["frame"] = frame;
  decisions["lines"] = lines;
  decisions_ = std::move(decisions);
}

bool Detector::guided_frames() const {
  return params_.full_detect_every > 1 && params_.refinement == Refinement::Outline;
}

bool Detector::model_guided_frames() const {
  if (!(params_.full_detect_every > 1 && params_.refinement == Refinement::Model)) return false;
  switch (params_.model_guided_frames) {
    case ModelGuidedFrames::Never: return false;
    case ModelGuidedFrames::Always: return true;
    case ModelGuidedFrames::Radial: return appearance_->empty() || appearance_->grids.empty();  // not learned yet: the first frame learns it
  }
  return false;
}

bool Detector::uses_expected_positions() const {
  return params_.seed_from_previous || guided_frames() || model_guided_frames();
}

GuidedReport Detector::guided() const { return guided_->report; }

nlohmann::json to_json(const GuidedReport& g) {
  return {{"full_frames", g.full_frames}, {"guided_frames", g.guided_frames}, {"refined", g.refined},
          {"lost", g.lost}, {"found_new", g.found_new}, {"searched", g.searched}, {"first_window_px", g.first_window_px},
          {"seconds", {{"refine", g.refine_s}, {"search", g.search_s}, {"crops", g.crops_s}, {"merge", g.merge_s},
                       {"full", g.full_s}}}};
}

nlohmann::json to_json(const AppearanceReport& a) {
  if (a.kind.empty()) return nullptr;
  nlohmann::json j = {{"kind", a.kind}, {"learned_on_frame", a.learned_on_frame}};
  for (const auto& [k, v] : a.values) j[k] = v;
  return j;
}

AppearanceReport Detector::appearance() const {
  AppearanceReport r;
  const detail::Appearance& a = *appearance_;
  if (a.empty()) return r;
  r.kind = a.has_shaded ? "shaded" : "radial";
  r.learned_on_frame = learned_on_;
  r.values = {{"radius_px", a.radius_px},
              {"edge_width_px", a.edge_width_px},
              {"background", a.background},
              {"contrast", a.contrast},
              {"support_radius_px", a.rmax()}};
  if (a.has_shaded) {
    const auto& s = a.shaded;
    r.values.insert({{"light_x_px", s.light_x},
                     {"light_y_px", s.light_y},
                     {"light_z_px", s.light_z},
                     {"ambient", s.ambient},
                     {"diffuse", s.diffuse},
                     {"specular", s.specular},
                     {"shininess", s.shininess},
                     {"rim", s.rim},
                     {"rim_power", s.rim_power},
                     {"rim_diffuse", s.rim_diffuse},
                     {"rim_diffuse_power", s.rim_diffuse_power},
                     {"blur_px", s.blur}});
  }
  return r;
}

}  // namespace ptv::imaging
