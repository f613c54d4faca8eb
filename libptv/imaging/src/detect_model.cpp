// detect() with Refinement::Model: the particle's appearance is learned from the
// frame's confident outline detections, then every particle is fitted jointly
// (model.hpp), and the template finds what Hough missed.
//
//   outline stage (Hough + outline fit) -> confident detections
//   -> appearance (learned here, or carried over from earlier frames)
//   -> seeds: outline detections + template correlation peaks
//   -> joint fit -> seeds from the residual (what is still unexplained) -> joint fit
//   -> relearn from every fitted particle -> final fit -> accept
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "guided.hpp"
#include "internal.hpp"
#include "model.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/units.hpp"

namespace ptv::imaging::detail {

namespace {

double nominal_radius(const DetectParams& p) { return 0.5 * (p.r_min_px + p.r_max_px); }

// Which appearance a frame gets: "auto" follows the polarity (front-lit spheres
// are brighter than the gaps between them).
ModelAppearance appearance_kind(const DetectParams& p, Polarity polarity) {
  if (p.model_appearance != ModelAppearance::Auto) return p.model_appearance;
  return polarity == Polarity::BrightOnDark ? ModelAppearance::Shaded : ModelAppearance::Radial;
}

AppearanceOptions appearance_options(const DetectParams& p, ModelAppearance kind) {
  AppearanceOptions o;
  o.radius_px = nominal_radius(p);
  o.tiles = kind == ModelAppearance::Shaded ? p.model_tiles : 1;
  o.rmax_px = p.model_rmax_px > 0 ? p.model_rmax_px : o.radius_px + 3.0;
  return o;
}

// Up to `limit` particles spread over the frame whose windows (R + 2 px) do not
// touch each other or the image border: the shading fit's sample.
std::vector<int> sparse_subset(const std::vector<ModelParticle>& ps, const cv::Size& size, double r, int limit) {
  const double reach = r + 2.0, cell = 2 * reach + 2;
  std::vector<int> chosen;
  std::vector<char> taken(ps.size(), 0);
  const int nx = std::max(1, static_cast<int>(size.width / cell)), ny = std::max(1, static_cast<int>(size.height / cell));
  std::vector<int> best(static_cast<std::size_t>(nx * ny), -1);
  std::vector<double> best_d(best.size(), 1e300);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const auto& p = ps[k];
    if (p.x < reach + 1 || p.y < reach + 1 || p.x > size.width - reach - 2 || p.y > size.height - reach - 2) continue;
    const int cx = std::min(nx - 1, static_cast<int>(p.x / cell)), cy = std::min(ny - 1, static_cast<int>(p.y / cell));
    const double d = std::hypot(p.x - (cx + 0.5) * cell, p.y - (cy + 0.5) * cell);
    const std::size_t c = static_cast<std::size_t>(cy * nx + cx);
    if (d < best_d[c]) {
      best_d[c] = d;
      best[c] = static_cast<int>(k);
    }
  }
  std::vector<int> cand;
  for (int b : best)
    if (b >= 0) cand.push_back(b);
  const std::size_t stride = std::max<std::size_t>(1, cand.size() / static_cast<std::size_t>(limit));
  for (std::size_t q = 0; q < cand.size(); q += stride) {
    const auto& p = ps[static_cast<std::size_t>(cand[q])];
    const bool clash = std::any_of(chosen.begin(), chosen.end(), [&](int o) {
      return std::hypot(ps[static_cast<std::size_t>(o)].x - p.x, ps[static_cast<std::size_t>(o)].y - p.y) < 2 * reach + 1;
    });
    if (!clash) chosen.push_back(cand[q]);
  }
  return chosen;
}

// Front-lit spheres: shading fitted to a sample of spheres, centres refitted
// with it, a few rounds (each round's centres are less biased than the last).
// `image`: clipped pixels NaN (not fitted); `plain`: the same without NaN (first guesses).
Appearance learn_shaded(const cv::Mat& image, const cv::Mat& plain, std::vector<ModelParticle> ps,
                        const AppearanceOptions& o, const ShadedParams* start) {
  if (ps.size() < 10) return {};
  std::vector<Candidate> cands;
  for (const auto& q : ps) {
    Candidate c;
    c.x = q.x;
    c.y = q.y;
    c.r = o.radius_px;
    cands.push_back(c);
  }
  ShadedParams s = start ? *start : initial_shaded(plain, cands, o.radius_px);
  Appearance a;
  for (int round = 0; round < 3; ++round) {
    const std::vector<int> subset = sparse_subset(ps, image.size(), o.radius_px, 100);
    if (subset.size() < 5) return {};
    a = rendered_appearance(s, image.size(), o.tiles, o.rmax_px);
    std::vector<char> in(ps.size(), 0);
    for (int k : subset) in[static_cast<std::size_t>(k)] = 1;
    std::vector<ModelParticle> rest;
    for (std::size_t k = 0; k < ps.size(); ++k)
      if (!in[k]) rest.push_back(ps[k]);
    const cv::Mat others = model_image(image.size(), a, rest) - a.background;
    s = fit_shaded(image, ps, subset, others, s);
    a = rendered_appearance(s, image.size(), o.tiles, o.rmax_px);
    fit_particles(image, a, ps);
  }
  return a;
}

// Adds `extra` seeds that are not within min_dist of any particle already there.
void add_new(std::vector<ModelParticle>& ps, const std::vector<Candidate>& extra, double min_dist) {
  for (const auto& c : extra) {
    const bool near = std::any_of(ps.begin(), ps.end(), [&](const ModelParticle& q) {
      return std::hypot(q.x - c.x, q.y - c.y) < min_dist;
    });
    if (!near) ps.push_back({c.x, c.y, 1.0});
  }
}

std::vector<Candidate> as_candidates(const std::vector<ModelParticle>& ps, double r) {
  std::vector<Candidate> out;
  out.reserve(ps.size());
  for (const auto& p : ps) {
    Candidate c;
    c.x = p.x;
    c.y = p.y;
    c.r = r;
    c.quality = p.quality;
    c.ok = true;
    out.push_back(c);
  }
  return out;
}

// A particle a fit accepts: correlated with its template, a plausible gain,
// inside the image.
bool is_plausible(const ModelParticle& p, const cv::Size& size, double min_quality) {
  return p.quality >= min_quality && p.g > 0.3 && p.g < 3.0 && p.x >= -0.5 && p.y >= -0.5 &&
         p.x <= size.width - 0.5 && p.y <= size.height - 0.5;
}

std::vector<ModelParticle> plausible(const std::vector<ModelParticle>& ps, const cv::Size& size, double min_quality) {
  std::vector<ModelParticle> out;
  for (const auto& p : ps)
    if (is_plausible(p, size, min_quality)) out.push_back(p);
  return out;
}

// Candidates inside the mask -> detections, in reading order (row, then column).
void emit(FrameDetections& result, const std::vector<Candidate>& cands, const calib::Masks* masks) {
  for (const auto& c : cands) {
    if (masks && !masks->allows(c.x, c.y)) continue;
    result.detections.push_back({c.x, c.y, c.r, std::clamp(c.quality, 0.0, 1.0)});
  }
  std::sort(result.detections.begin(), result.detections.end(),
            [](const Detection& x, const Detection& y) { return x.y != y.y ? x.y < y.y : x.x < y.x; });
}

/// Unexplained blobs larger than this many disks (or wider than this many
/// radii at half resolution, i.e. diameters) are not searched ...
constexpr int kMaxBlobDisks = 4;
/// ... unless most of the blob (more than this share of its pixels) was
/// explained at the last full detection: then it is particles a guided frame
/// lost together, searched up to this many radii wide (cost).
constexpr double kMaxStaticShare = 0.5;
constexpr int kMaxLostBlobRadii = 24;

// The half-resolution residual `half` where it looks like an unexplained
// particle (255): above half the template's centre level, eroded (slivers
// along misfit edges and gaps are not particles). Empty without a template.
cv::Mat unexplained_mask_half(const cv::Mat& half, const Appearance& a) {
  cv::Mat level, mask;
  const double centre = a.coef.empty() ? 0.0 : a.coef.front();  // the template at the centre; its sign is the polarity
  if (!(std::abs(centre) > 0) || a.radius_px <= 0) return mask;
  half.convertTo(level, CV_32F, 1.0 / centre, -a.background / centre);  // ~1 inside an unexplained particle
  cv::compare(level, 0.5, mask, cv::CMP_GT);
  cv::erode(mask, mask, cv::Mat());
  return mask;
}

// Pixels of each label of `labels` (n labels) that `static_mask` marks.
std::vector<int> static_pixels_per_label(const cv::Mat& labels, int n, const cv::Mat& static_mask) {
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  if (static_mask.empty() || static_mask.size() != labels.size()) return count;
  for (int i = 0; i < labels.rows; ++i) {
    const int* l = labels.ptr<int>(i);
    const std::uint8_t* m = static_mask.ptr<std::uint8_t>(i);
    for (int j = 0; j < labels.cols; ++j)
      if (l[j] > 0 && m[j]) ++count[static_cast<std::size_t>(l[j])];
  }
  return count;
}

// Where the fitted particles leave a particle's shadow (or light)
// unexplained: blobs of the residual at half resolution (`half`; `full`: the
// frame's size), at least a third of a disk, as boxes (full resolution)
// padded to hold a template around them. `static_mask` (optional, half
// resolution): what the last full detection left unexplained.
std::vector<cv::Rect> unexplained_boxes_half(const cv::Mat& half, const cv::Size& full, const Appearance& a,
                                             const cv::Mat& static_mask = cv::Mat()) {
  std::vector<cv::Rect> boxes;
  const cv::Mat mask = unexplained_mask_half(half, a);
  if (mask.empty()) return boxes;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const double min_area = units::pi * 0.25 * a.radius_px * a.radius_px / 3.0;
  const auto area = [&](int k) { return static_cast<double>(stats.at<int>(k, cv::CC_STAT_AREA)); };
  const auto extent = [&](int k) { return std::max(stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT)); };
  // More than a few particles: walls, an obstacle, a frame edge (left to the
  // full detections), unless it was explained at the last full detection.
  const auto few = [&](int k) { return area(k) <= kMaxBlobDisks * 3 * min_area && extent(k) <= kMaxBlobDisks * a.radius_px; };
  const auto may_be_lost = [&](int k) { return !static_mask.empty() && extent(k) <= kMaxLostBlobRadii * a.radius_px; };
  // The pixels static_mask marks in each blob: a pass over the frame, made
  // only when a blob larger than a few disks asks for them.
  bool count_static = false;
  for (int k = 1; k < n && !count_static; ++k) count_static = area(k) >= min_area && !few(k) && may_be_lost(k);
  const std::vector<int> static_pixels =
      count_static ? static_pixels_per_label(labels, n, static_mask) : std::vector<int>(static_cast<std::size_t>(n), 0);
  const int pad = static_cast<int>(std::ceil(a.rmax())) + 2;
  const cv::Rect frame(0, 0, full.width, full.height);
  for (int k = 1; k < n; ++k) {
    if (area(k) < min_area) continue;
    const bool lost = may_be_lost(k) && static_pixels[static_cast<std::size_t>(k)] <= kMaxStaticShare * area(k);
    if (!few(k) && !lost) continue;
    cv::Rect box(2 * stats.at<int>(k, cv::CC_STAT_LEFT) - pad, 2 * stats.at<int>(k, cv::CC_STAT_TOP) - pad,
                 2 * stats.at<int>(k, cv::CC_STAT_WIDTH) + 2 * pad, 2 * stats.at<int>(k, cv::CC_STAT_HEIGHT) + 2 * pad);
    box &= frame;
    if (box.width > 2 * pad + 2 && box.height > 2 * pad + 2) boxes.push_back(box);
  }
  return boxes;
}

std::vector<cv::Rect> unexplained_boxes(const cv::Mat& residual, const Appearance& a,
                                        const cv::Mat& static_mask = cv::Mat()) {
  cv::Mat half;
  cv::resize(residual, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  return unexplained_boxes_half(half, residual.size(), a, static_mask);
}

// The template's correlation peaks in `residual_box` (the residual inside
// `box`), appended to `out` in frame coordinates.
void add_seeds_in_box(const cv::Mat& residual_box, const cv::Rect& box, const Appearance& a, double threshold,
                      double min_dist, std::vector<Candidate>& out) {
  for (Candidate c : template_seeds(residual_box, a, threshold, min_dist)) {
    c.x += box.x;
    c.y += box.y;
    out.push_back(c);
  }
}

// The template's correlation peaks in the boxes of `residual`, in frame coordinates.
std::vector<Candidate> seeds_in_boxes(const cv::Mat& residual, const std::vector<cv::Rect>& boxes, const Appearance& a,
                                      double threshold, double min_dist) {
  std::vector<Candidate> out;
  for (const auto& box : boxes) add_seeds_in_box(residual(box), box, a, threshold, min_dist, out);
  return out;
}

}  // namespace

FrameDetections detect_model(const cv::Mat& image, std::int64_t frame, const DetectParams& p, const calib::Masks* masks,
                             const std::vector<Detection>& extra_seeds, Appearance* carried, cv::Mat* prepared_fit) {
  FrameDetections result;
  result.frame = frame;
  const Prepared prep = prepare(image, p);
  if (prepared_fit) *prepared_fit = prep.fit;
  const OutlineStage outline = outline_stage(prep, p, extra_seeds);
  // Fits skip clipped pixels (NaN); seeding correlates the image as it is.
  cv::Mat fit_image = prep.fit.clone();
  if (!prep.saturated.empty()) fit_image.setTo(std::numeric_limits<float>::quiet_NaN(), prep.saturated);
  const double min_dist = p.min_dist_frac * 2.0 * p.r_min_px;
  const ModelAppearance kind = appearance_kind(p, outline.polarity);
  const AppearanceOptions options = appearance_options(p, kind);

  // 1. The appearance: carried over from earlier frames, or learned from this
  //    frame's confident outline detections.
  Appearance learned;
  Appearance& a = carried ? *carried : learned;
  const bool learn_here = a.empty();
  if (learn_here) {
    std::vector<ModelParticle> confident;
    for (const auto& c : outline.accepted)
      if (c.quality >= 0.6) confident.push_back({c.x, c.y, 1.0});
    a = kind == ModelAppearance::Shaded ? learn_shaded(fit_image, prep.fit, confident, options, nullptr)
                                        : learn_appearance(fit_image, as_candidates(confident, 0), options);
    if (a.empty()) {
      // Nothing to learn from (too few confident disks, or a shading fit that
      // failed): the outline's detections stand for this frame, and the next
      // frame tries to learn again.
      emit(result, outline.accepted, masks);
      return result;
    }
  }

  // 2. Seeds: the outline's detections and the template's correlation peaks; fit.
  std::vector<ModelParticle> ps;
  for (const auto& c : outline.accepted) ps.push_back({c.x, c.y, 1.0});
  add_new(ps, template_seeds(prep.fit, a, p.model_seed_threshold, min_dist), min_dist);
  fit_particles(fit_image, a, ps);
  ps = plausible(ps, image.size(), p.min_quality);

  // 3. What the model does not explain yet: disks that both seedings missed.
  const cv::Mat residual = prep.fit - model_image(image.size(), a, ps) + a.background;
  const std::size_t before = ps.size();
  add_new(ps, template_seeds(residual, a, p.model_seed_threshold, min_dist), min_dist);
  if (ps.size() > before) {
    fit_particles(fit_image, a, ps);
    ps = plausible(ps, image.size(), p.min_quality);
  }

  // 4. Learned here: relearn from every fitted particle (centres and gains now
  //    better than the outline's), then the final fit.
  if (learn_here) {
    std::vector<double> gains;
    for (const auto& q : ps) gains.push_back(q.g);
    Appearance relearned = kind == ModelAppearance::Shaded
                               ? learn_shaded(fit_image, prep.fit, ps, options, &a.shaded)
                               : learn_appearance(fit_image, as_candidates(ps, a.radius_px), options, gains);
    if (!relearned.empty()) a = std::move(relearned);
    fit_particles(fit_image, a, ps);
    ps = plausible(ps, image.size(), p.min_quality);
  }

  emit(result, suppress_overlaps(as_candidates(ps, a.radius_px), min_dist, p.max_overlap_frac), masks);
  return result;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The image the full detection fits (prepare()'s `fit`), and the same with clipped pixels NaN.
void guided_fit_images(const cv::Mat& image, const DetectParams& p, cv::Mat& fit, cv::Mat& fit_image) {
  fit = to_unit_float(image);
  if (p.normalise_background && p.model_flatten_radii > 0)
    fit = flatten_illumination(fit, nominal_radius(p), p.model_flatten_radii);
  fit_image = fit.clone();
  if (const cv::Mat clipped = saturation_mask(image); !clipped.empty())
    fit_image.setTo(std::numeric_limits<float>::quiet_NaN(), clipped);
}

// A guided frame's end: overlaps suppressed (timed as `merge`), the frame counted.
std::vector<Candidate> merge_guided(const std::vector<ModelParticle>& ps, std::size_t n_expected, std::size_t n_refined,
                                    std::int64_t lost, const Appearance& a, const DetectParams& p, GuidedState& s) {
  const auto started = Clock::now();
  const double min_dist = p.min_dist_frac * 2.0 * p.r_min_px;
  std::vector<Candidate> found = suppress_overlaps(as_candidates(ps, a.radius_px), min_dist, p.max_overlap_frac);
  s.report.merge_s += seconds_since(started);
  count_guided_frame(s, n_expected, n_refined, found.size(), lost);
  return found;
}

// Splits fitted particles into those kept (plausible, within half a radius of
// where their track expected them) and the number lost.
std::int64_t keep_near(std::vector<ModelParticle>& ps, const std::vector<Detection>& expected, const Appearance& a,
                       const cv::Size& size, double min_quality, std::vector<ModelParticle>* dropped) {
  std::vector<ModelParticle> kept;
  kept.reserve(ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const bool near = std::hypot(ps[k].x - expected[k].x, ps[k].y - expected[k].y) <= 0.5 * a.radius_px;
    if (near && is_plausible(ps[k], size, min_quality))
      kept.push_back(ps[k]);
    else if (dropped)
      dropped->push_back(ps[k]);
  }
  const auto lost = static_cast<std::int64_t>(ps.size() - kept.size());
  ps = std::move(kept);
  return lost;
}

/// A guided fit whose band correlates less than this share of the frame's
/// median is a misfit (a particle whose motion its track mispredicted by
/// more than the fit could recover, left between two particles: measured
/// band correlations 0.30-0.4, where 99 % of the right fits give above 0.81
/// and the median is 1.0 on clean footage): dropped, its place searched.
constexpr double kGuidedQualityShare = 0.6;

double guided_min_quality(const std::vector<ModelParticle>& ps, double min_quality) {
  if (ps.empty()) return min_quality;
  std::vector<double> q;
  q.reserve(ps.size());
  for (const auto& x : ps) q.push_back(x.quality);
  return std::max(min_quality, kGuidedQualityShare * median_high(std::move(q)));
}

// The template's correlation peaks in each box of the residual `fit` minus the
// model of `ps` (rendered only in the box), in frame coordinates.
std::vector<Candidate> seeds_in_residual_boxes(const cv::Mat& fit, const std::vector<ModelParticle>& ps,
                                               const std::vector<cv::Rect>& boxes, const Appearance& a,
                                               double threshold, double min_dist) {
  std::vector<Candidate> out;
  const double reach = a.rmax() + 1;
  for (const auto& box : boxes) {
    std::vector<ModelParticle> inside;
    for (const auto& q : ps)
      if (q.x > box.x - reach && q.y > box.y - reach && q.x < box.br().x + reach && q.y < box.br().y + reach)
        inside.push_back({q.x - box.x, q.y - box.y, q.g});
    add_seeds_in_box(fit(box) - model_image(box.size(), a, inside) + a.background, box, a, threshold, min_dist, out);
  }
  return out;
}

// detect_model_guided for the radial appearance: the particles fitted on their
// edge bands (fit_edge_band), the residual at half resolution.
std::vector<Candidate> detect_model_guided_on_edges(const cv::Mat& image, const std::vector<Detection>& expected,
                                                   const DetectParams& p, const Appearance& a, GuidedState& s) {
  auto started = Clock::now();
  cv::Mat fit, fit_image;
  guided_fit_images(image, p, fit, fit_image);
  const double min_dist = p.min_dist_frac * 2.0 * p.r_min_px;
  const EdgeBand band = edge_band(a);
  std::vector<ModelParticle> ps;
  ps.reserve(expected.size());
  for (const auto& e : expected) ps.push_back({e.x, e.y, 1.0});
  fit_edge_band(fit_image, a, band, ps, edge_band_schedule(), s.pool.get());
  const std::int64_t lost = keep_near(ps, expected, a, image.size(), guided_min_quality(ps, p.min_quality), nullptr);
  const std::size_t n_refined = ps.size();
  s.report.refine_s += seconds_since(started);
  started = Clock::now();

  // New particles: the template's peaks where the fitted ones leave a particle unexplained.
  cv::Mat half;
  cv::resize(fit, half, cv::Size(fit.cols / 2, fit.rows / 2), 0, 0, cv::INTER_AREA);
  half -= model_image_half(image.size(), a, ps) - a.background;
  const std::vector<cv::Rect> boxes = unexplained_boxes_half(half, image.size(), a, s.static_unexplained_half);
  add_new(ps, seeds_in_residual_boxes(fit, ps, boxes, a, p.model_seed_threshold, min_dist), min_dist);
  s.report.searched += static_cast<std::int64_t>(boxes.size());
  s.report.search_s += seconds_since(started);
  started = Clock::now();
  if (ps.size() > n_refined) {
    for (std::size_t k = 0; k < n_refined; ++k) ps[k].fixed = true;
    fit_edge_band(fit_image, a, band, ps, FitSchedule{});
    ps.erase(std::remove_if(ps.begin() + static_cast<std::ptrdiff_t>(n_refined), ps.end(),
                            [&](const ModelParticle& q) { return !is_plausible(q, image.size(), p.min_quality); }),
             ps.end());
  }
  s.report.crops_s += seconds_since(started);
  return merge_guided(ps, expected.size(), n_refined, lost, a, p, s);
}

}  // namespace

void remember_unexplained(const cv::Mat& fit, const std::vector<Detection>& found, const Appearance& a,
                          GuidedState& s) {
  s.static_unexplained_half.release();
  if (a.empty()) return;
  cv::Mat half;
  std::vector<ModelParticle> ps;
  ps.reserve(found.size());
  for (const auto& d : found) ps.push_back({d.x, d.y, 1.0});
  cv::resize(fit - model_image(fit.size(), a, ps) + a.background, half, cv::Size(fit.cols / 2, fit.rows / 2), 0, 0,
             cv::INTER_AREA);
  s.static_unexplained_half = unexplained_mask_half(half, a);
}

// A track-guided frame of the model method: the particles the tracks expect
// are fitted where they are expected (back-lit on their edge bands, front-lit
// on their whole windows); new particles are the template's correlation peaks
// in what the fitted particles leave unexplained; no Hough, no outline.
std::vector<Candidate> detect_model_guided(const cv::Mat& image, const std::vector<Detection>& expected,
                                           const DetectParams& p, const Appearance& a, GuidedState& s) {
  if (a.grids.empty()) return detect_model_guided_on_edges(image, expected, p, a, s);
  auto started = Clock::now();
  cv::Mat fit, fit_image;
  guided_fit_images(image, p, fit, fit_image);
  const double min_dist = p.min_dist_frac * 2.0 * p.r_min_px;

  std::vector<ModelParticle> ps;
  ps.reserve(expected.size());
  for (const auto& e : expected) ps.push_back({e.x, e.y, 1.0});
  cv::Mat model;
  fit_particles(fit_image, a, ps, guided_schedule(), &model);
  // A particle is lost when its fit fails or wanders off: more than half a
  // radius from where its track expected it. The lost leave the model image.
  std::vector<ModelParticle> dropped;
  const std::int64_t lost = keep_near(ps, expected, a, image.size(), p.min_quality, &dropped);
  std::vector<ModelParticle>& kept = ps;
  for (auto& q : dropped) q.g = -q.g;
  add_to_model(model, a, dropped);
  s.report.refine_s += seconds_since(started);
  started = Clock::now();

  // New particles: correlation peaks of what the fitted ones leave unexplained,
  // fitted with the others held (they are already fitted).
  const std::size_t n_refined = kept.size();
  const cv::Mat residual = fit - model + a.background;
  const std::vector<cv::Rect> boxes = unexplained_boxes(residual, a, s.static_unexplained_half);
  add_new(kept, seeds_in_boxes(residual, boxes, a, p.model_seed_threshold, min_dist), min_dist);
  s.report.searched += static_cast<std::int64_t>(boxes.size());
  s.report.search_s += seconds_since(started);
  started = Clock::now();
  if (kept.size() > n_refined) {
    for (std::size_t k = 0; k < n_refined; ++k) kept[k].fixed = true;
    fit_particles(fit_image, a, kept);
    for (auto& q : kept) q.fixed = false;
    kept = plausible(kept, image.size(), p.min_quality);
  }
  s.report.crops_s += seconds_since(started);
  return merge_guided(kept, expected.size(), n_refined, lost, a, p, s);
}

}  // namespace ptv::imaging::detail
