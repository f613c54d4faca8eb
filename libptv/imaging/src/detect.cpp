// detect(): composes the stages in internal.hpp (see detect.hpp for the pipeline).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/order_stats.hpp"

namespace ptv::imaging {

namespace {
using detail::Candidate;

using detail::Prepared;

constexpr int kMinFrameSidePx = 8;  // below this no disk outline can be fitted

cv::Mat blurred(const cv::Mat& m, double sigma) {
  if (sigma <= 0) return m;
  cv::Mat out;
  cv::GaussianBlur(m, out, cv::Size(), sigma);
  return out;
}

// Sizes first: on a frame smaller than a bead OpenCV asserts (a 1x1 frame)
// or allocates without bound (a 1e6 px radius) instead of saying what is wrong.
void check_frame_holds_a_bead(const cv::Mat& image, const DetectParams& p) {
  const double bead_px = 2 * p.r_min_px;
  if (image.empty() || (image.cols >= kMinFrameSidePx && image.rows >= kMinFrameSidePx &&
                        bead_px <= std::min(image.cols, image.rows)))
    return;
  char what[256];
  std::snprintf(what, sizeof what,
                "frame is %dx%d px but a bead is %.4g px across (smallest radius searched %.4g px; frames need at "
                "least %d px a side): check mm_per_px and diameter_mm (or `radius_px`)",
                image.cols, image.rows, bead_px, p.r_min_px, kMinFrameSidePx);
  throw InputError(describe("imaging::detect", what));
}
// Refines seeds with the chosen method; quality always from the outline check
// except for None (Hough's own accept decision, quality 1).
std::vector<Candidate> refine_all(const std::vector<Candidate>& seeds, const cv::Mat& smooth, const cv::Mat& weights,
                                  int edge_sign, const DetectParams& p) {
  std::vector<Candidate> out;
  out.reserve(seeds.size());
  for (const auto& s : seeds) {
    if (p.refinement == Refinement::None) {
      Candidate c = s;
      c.quality = 1.0;
      c.contrast = 1.0;
      out.push_back(c);
      continue;
    }
    Candidate c = detail::refine_outline(smooth, s, edge_sign, p);
    if (!c.ok) continue;
    if (p.refinement == Refinement::Centroid) {
      const Candidate m = detail::refine_centroid(weights, s);
      c.x = m.x;
      c.y = m.y;
    }
    out.push_back(c);
  }
  return out;
}

// Greedy non-maximum suppression: best quality first, drop any candidate
// closer than min_dist to one already kept, or overlapping it by more than
// max_overlap_frac of the radii (disks are hard). Kept disks are bucketed in a
// flat grid of cells at least as large as any clash distance, so each
// candidate looks at the kept disks of its 3 x 3 cells only: O(N) for a frame
// of disks. Candidates with a non-finite centre are dropped.
std::vector<Candidate> suppress(std::vector<Candidate> cands, double min_dist, double max_overlap_frac) {
  cands.erase(std::remove_if(cands.begin(), cands.end(),
                             [](const Candidate& c) { return !std::isfinite(c.x) || !std::isfinite(c.y); }),
              cands.end());
  std::vector<Candidate> kept;
  if (cands.empty()) return kept;
  std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.quality > b.quality; });
  double r_max = 0, x0 = cands[0].x, x1 = x0, y0 = cands[0].y, y1 = y0;
  for (const auto& c : cands) {
    r_max = std::max(r_max, c.r);
    x0 = std::min(x0, c.x);
    x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
  }
  // At most 2048 cells a side: cells larger than the clash distance only cost time.
  constexpr int kMaxCells = 2048;
  const double cell = std::max({min_dist, 2 * (1 - max_overlap_frac) * r_max, 1.0, (x1 - x0) / (kMaxCells - 1),
                                (y1 - y0) / (kMaxCells - 1)});
  const int nx = static_cast<int>((x1 - x0) / cell) + 1, ny = static_cast<int>((y1 - y0) / cell) + 1;
  std::vector<int> head(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), -1), next;
  auto cell_of = [&](double v, double v0, int n) { return std::min(n - 1, static_cast<int>((v - v0) / cell)); };
  kept.reserve(cands.size());
  next.reserve(cands.size());
  for (const auto& c : cands) {
    const int gx = cell_of(c.x, x0, nx), gy = cell_of(c.y, y0, ny);
    bool clash = false;
    for (int iy = std::max(0, gy - 1); iy <= std::min(ny - 1, gy + 1) && !clash; ++iy)
      for (int ix = std::max(0, gx - 1); ix <= std::min(nx - 1, gx + 1) && !clash; ++ix)
        for (int k = head[static_cast<std::size_t>(iy) * nx + ix]; k >= 0; k = next[static_cast<std::size_t>(k)]) {
          const double dx = kept[static_cast<std::size_t>(k)].x - c.x, dy = kept[static_cast<std::size_t>(k)].y - c.y;
          const double d = std::sqrt(dx * dx + dy * dy);
          if (d < min_dist || d < (1 - max_overlap_frac) * (kept[static_cast<std::size_t>(k)].r + c.r)) {
            clash = true;
            break;
          }
        }
    if (!clash) {
      int& h = head[static_cast<std::size_t>(gy) * nx + gx];
      next.push_back(h);
      h = static_cast<int>(kept.size());
      kept.push_back(c);
    }
  }
  return kept;
}

// The frame with found disks painted with the background level, for a second Hough pass.
cv::Mat paint_out(const cv::Mat& smooth, const std::vector<Candidate>& found) {
  cv::Mat covered(smooth.size(), CV_8U, cv::Scalar(0));
  constexpr int kShift = 4;  // sub-pixel circle drawing
  auto fixed = [](double v) { return static_cast<int>(std::lround(v * (1 << kShift))); };
  for (const auto& c : found)
    cv::circle(covered, cv::Point(fixed(c.x), fixed(c.y)), fixed(c.r + 2.0), cv::Scalar(255), cv::FILLED, cv::LINE_8,
               kShift);
  cv::Mat free_px;
  cv::bitwise_not(covered, free_px);
  if (cv::countNonZero(free_px) < 50) return {};
  const double bg = cv::mean(smooth, free_px)[0];
  cv::Mat painted = smooth.clone();
  painted.setTo(cv::Scalar(bg), covered);
  return painted;
}

int edge_sign_for(const cv::Mat& edges, const std::vector<Candidate>& seeds, const DetectParams& p) {
  if (p.refinement == Refinement::None) return 1;  // unused
  switch (p.outline_edge) {
    case OutlineEdge::Rising: return +1;
    case OutlineEdge::Falling: return -1;
    case OutlineEdge::Auto: break;
  }
  return detail::outer_edge_sign(edges, seeds, p);
}

}  // namespace

namespace detail {

cv::Mat saturation_mask(const cv::Mat& image) {
  // A clipped highlight is a plateau at the frame's maximum: such pixels only
  // say "at least this bright" and must not be fitted as if they were exact.
  double mx = 0;
  cv::minMaxLoc(image, nullptr, &mx);
  cv::Mat mask = image >= mx;
  if (static_cast<std::size_t>(cv::countNonZero(mask)) < std::max<std::size_t>(20, image.total() / 5000)) return {};
  return mask;
}

Prepared prepare(const cv::Mat& image, const DetectParams& p) {
  check_frame_holds_a_bead(image, p);
  Prepared out;
  out.unit = to_unit_float(image);
  const double r = 0.5 * (p.r_min_px + p.r_max_px);
  if (p.refinement == Refinement::Model)
    out.fit = p.normalise_background && p.model_flatten_radii > 0 ? flatten_illumination(out.unit, r, p.model_flatten_radii)
                                                                  : out.unit;
  if (p.normalise_background) out.unit = flatten_illumination(out.unit, r);
  if (p.refinement == Refinement::Model) out.saturated = saturation_mask(image);
  out.hough = blurred(out.unit, std::max(p.hough_smooth_sigma_px, 0.08 * p.r_min_px));
  out.edges = blurred(out.unit, std::max(p.edge_smooth_sigma_px, 0.04 * p.r_min_px));
  return out;
}

}  // namespace detail

using detail::prepare;

Polarity estimate_polarity(const cv::Mat& image, const DetectParams& params) {
  validate(params);
  const Prepared prep = prepare(image, params);
  return detail::polarity_from_seeds(prep.edges, detail::hough_seeds(prep.hough, params));
}

FrameDetections detect(const cv::Mat& image, std::int64_t frame, const DetectParams& p, const calib::Masks* masks) {
  return detect(image, frame, p, masks, {});
}

namespace detail {

OutlineStage outline_stage(const Prepared& prep, const DetectParams& p, const std::vector<Detection>& extra_seeds) {
  OutlineStage st;
  std::vector<Candidate> seeds = hough_seeds(prep.hough, p);
  if (seeds.empty() && extra_seeds.empty()) return st;
  // Polarity and edge sign are decided from Hough's seeds only (extra seeds
  // repeat earlier decisions); the extra ones are refined with them.
  const std::vector<Candidate> hough = seeds;
  for (const auto& d : extra_seeds) {
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.r)) continue;
    Candidate c;
    c.x = d.x;
    c.y = d.y;
    c.r = std::clamp(d.r, p.r_min_px, p.r_max_px);
    c.ok = true;
    seeds.push_back(c);
  }

  const std::vector<Candidate>& deciding = hough.empty() ? seeds : hough;
  double agreement = 1.0;
  st.polarity = p.polarity == Polarity::Auto ? polarity_from_seeds(prep.edges, deciding, &agreement) : p.polarity;
  st.hole_test = p.polarity != Polarity::Auto || agreement >= p.hole_test_min_agreement;
  const int edge_sign = edge_sign_for(prep.edges, deciding, p);
  st.edge_sign = edge_sign;
  cv::Mat weights;  // centroid weights: ~1 inside disks, ~0 on the background
  if (p.refinement == Refinement::Centroid) {
    if (st.polarity == Polarity::DarkOnBright)
      cv::subtract(cv::Scalar(1.0), prep.edges, weights);
    else
      weights = prep.edges.clone();
    cv::max(weights, 0.0, weights);
    cv::min(weights, 1.0, weights);
  }

  const double min_dist = p.min_dist_frac * 2.0 * p.r_min_px;
  std::vector<Candidate> found = suppress(refine_all(seeds, prep.edges, weights, edge_sign, p), min_dist, p.max_overlap_frac);

  if (p.second_pass && !found.empty()) {
    const cv::Mat painted = paint_out(prep.hough, found);
    if (!painted.empty()) {
      std::vector<Candidate> extra;
      // Found disks are gone from the painted image, so a lower accumulator
      // threshold finds the misses without flooding the frame with false seeds.
      for (const auto& s : hough_seeds(painted, p, 2.0 / 3.0)) {
        const bool near = std::any_of(found.begin(), found.end(), [&](const Candidate& c) {
          return std::hypot(c.x - s.x, c.y - s.y) < min_dist;
        });
        if (!near) extra.push_back(s);
      }
      std::vector<Candidate> refined = refine_all(extra, prep.edges, weights, edge_sign, p);
      found.insert(found.end(), refined.begin(), refined.end());
      found = suppress(std::move(found), min_dist, p.max_overlap_frac);
    }
  }

  // Weak-contrast candidates are texture or gaps, not disks.
  std::vector<double> contrasts;
  for (const auto& c : found) contrasts.push_back(c.contrast);
  const double median_contrast = contrasts.empty() ? 0.0 : median(std::move(contrasts));
  for (const auto& c : found) {
    if (!(c.quality >= p.min_quality) || c.contrast < 0.25 * median_contrast) continue;
    // A hole in the packing is ringed by its neighbours' outlines and can pass
    // for a disk; its inside is background, so its polarity is the wrong way round.
    if (p.refinement != Refinement::None && st.hole_test) {
      const double s = surround_minus_inside(prep.edges, c);
      if (st.polarity == Polarity::DarkOnBright ? s <= 0 : s >= 0) continue;
    }
    st.accepted.push_back(c);
  }
  return st;
}

FrameDetections to_frame_detections(const std::vector<Candidate>& cands, std::int64_t frame, const calib::Masks* masks) {
  FrameDetections result;
  result.frame = frame;
  result.detections.reserve(cands.size());
  for (const auto& c : cands) {
    if (masks && !masks->allows(c.x, c.y)) continue;
    result.detections.push_back({c.x, c.y, c.r, std::clamp(c.quality, 0.0, 1.0)});
  }
  std::sort(result.detections.begin(), result.detections.end(),
            [](const Detection& a, const Detection& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return result;
}

std::vector<Candidate> suppress_overlaps(std::vector<Candidate> cands, double min_dist, double max_overlap_frac) {
  return suppress(std::move(cands), min_dist, max_overlap_frac);
}

}  // namespace detail

FrameDetections detect(const cv::Mat& image, std::int64_t frame, const DetectParams& p, const calib::Masks* masks,
                       const std::vector<Detection>& extra_seeds) {
  validate(p);
  if (p.refinement == Refinement::Model) return detail::detect_model(image, frame, p, masks, extra_seeds, nullptr);
  return detail::to_frame_detections(detail::outline_stage(prepare(image, p), p, extra_seeds).accepted, frame, masks);
}

}  // namespace ptv::imaging
