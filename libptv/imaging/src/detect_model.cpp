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
#include <cmath>
#include <limits>

#include "internal.hpp"
#include "model.hpp"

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

// Particles that a fit accepts: correlated with their template, a plausible
// gain, inside the image.
std::vector<ModelParticle> plausible(const std::vector<ModelParticle>& ps, const cv::Size& size, double min_quality) {
  std::vector<ModelParticle> out;
  for (const auto& p : ps) {
    if (!(p.quality >= min_quality) || !(p.g > 0.3 && p.g < 3.0)) continue;
    if (!(p.x >= -0.5 && p.y >= -0.5 && p.x <= size.width - 0.5 && p.y <= size.height - 0.5)) continue;
    out.push_back(p);
  }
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

}  // namespace

FrameDetections detect_model(const cv::Mat& image, std::int64_t frame, const DetectParams& p, const calib::Masks* masks,
                             const std::vector<Detection>& extra_seeds, Appearance* carried) {
  FrameDetections result;
  result.frame = frame;
  const Prepared prep = prepare(image, p);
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

}  // namespace ptv::imaging::detail
