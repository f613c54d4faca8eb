// Track-guided frames (DetectParams::full_detect_every > 0, mode fast).
//
// A full detection (Hough + outline) costs ~0.1 ms per disk, mostly in the
// outline's wide search and its Gauss-Newton fits. Between full detections a
// particle's track already says where it is to a fraction of a pixel at
// 500 fps, so:
//   - each expected disk is refined in a narrow window around its expected
//     outline (refine_near: ~1-2 us per disk);
//   - new particles (entering the view, or lost by a track) are looked for
//     only where the frame, at half resolution and thresholded between the
//     disks' and the background's grey levels, shows particle-like pixels that
//     no refined disk covers; each such blob gets the full detection on a crop.
// The caller (Detector) runs a full detection every full_detect_every frames,
// when nothing is expected, and after a frame that lost many particles.
#include "guided.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace ptv::imaging::detail {

namespace {

constexpr double kStep = 0.5;  // px between profile samples (as refine_outline)
constexpr double kMinEdgeOfFullScale = 0.002;  // per px

// A frame as plain pointer arithmetic: the sampling below runs ~10^6 times
// per frame, and cv::Mat's accessors are not all inlined. T is the frame's
// own pixel type (8 or 16 bits, or float): a 0.7 MB 8-bit frame stays in
// cache where its 2.9 MB float copy would not.
template <class T>
struct View {
  const T* data;
  std::size_t stride;  // elements per row
  double max_x, max_y;  // cols - 1, rows - 1
  int last_col, last_row;  // cols - 2, rows - 2: top-left corner of the last 2 x 2 cell
};

template <class T>
View<T> view_of(const cv::Mat& f) {
  return {f.ptr<T>(0), f.step1(), f.cols - 1.0, f.rows - 1.0, f.cols - 2, f.rows - 2};
}

template <class T>
inline float bilinear(const View<T>& f, int i, int j, float a, float b) {
  const T* r0 = f.data + static_cast<std::size_t>(i) * f.stride + j;
  const T* r1 = r0 + f.stride;
  return (1 - b) * ((1 - a) * static_cast<float>(r0[0]) + a * static_cast<float>(r0[1])) +
         b * ((1 - a) * static_cast<float>(r1[0]) + a * static_cast<float>(r1[1]));
}

template <class T>
inline bool sample_at(const View<T>& f, double x, double y, float& value) {
  if (!(x >= 0 && y >= 0 && x <= f.max_x && y <= f.max_y)) return false;
  const int j = std::min(static_cast<int>(x), f.last_col), i = std::min(static_cast<int>(y), f.last_row);
  value = bilinear(f, i, j, static_cast<float>(x - j), static_cast<float>(y - i));
  return true;
}

struct Edge {
  double rho = 0, strength = 0;
  bool found = false, inside = false;
};

// The outermost derivative peak of our sign at least half as strong as the
// strongest in [lo, hi] along one ray, at sub-sample precision (centroid of
// the peak), as refine_outline's narrow rounds find it.
template <class T>
Edge ray_edge_near(const View<T>& f, double cx, double cy, double c, double s, double lo, double hi, int sign,
                   float min_strength) {
  constexpr int kMax = 64;
  std::array<float, kMax> prof, d;  // not zeroed: every element read is written first
  Edge e;
  int n = std::min(kMax, static_cast<int>(std::ceil((hi - lo) / kStep)) + 5);
  const double x0 = cx + (lo - 2 * kStep) * c, y0 = cy + (lo - 2 * kStep) * s, dx = kStep * c, dy = kStep * s;
  const double x1 = x0 + (n - 1) * dx, y1 = y0 + (n - 1) * dy;
  if (std::min(x0, x1) >= 0 && std::min(y0, y1) >= 0 && std::max(x0, x1) < f.max_x && std::max(y0, y1) < f.max_y) {
    // The whole ray inside (its ends are): no bounds checks.
    for (int i = 0; i < n; ++i) {
      const double x = x0 + i * dx, y = y0 + i * dy;
      const int jj = static_cast<int>(x), ii = static_cast<int>(y);
      prof[i] = bilinear(f, ii, jj, static_cast<float>(x - jj), static_cast<float>(y - ii));
    }
  } else {
    for (int i = 0; i < n; ++i)
      if (!sample_at(f, x0 + i * dx, y0 + i * dy, prof[i])) {
        n = i;
        break;
      }
  }
  if (n < 7 || lo + (n - 3) * kStep < 0.5 * (lo + hi)) return e;  // cut short before the expected edge
  e.inside = true;
  for (int i = 1; i + 1 < n; ++i) d[i] = static_cast<float>(sign) * (prof[i + 1] - prof[i - 1]) / static_cast<float>(2 * kStep);
  float strongest = 0;
  for (int i = 2; i + 2 < n; ++i)
    if (d[i] > 0 && d[i] >= d[i - 1] && d[i] > d[i + 1]) strongest = std::max(strongest, d[i]);
  if (!(strongest > min_strength)) return e;
  for (int i = n - 3; i >= 2; --i) {
    if (!(d[i] >= 0.5f * strongest && d[i] >= d[i - 1] && d[i] > d[i + 1])) continue;
    // Sub-sample position: vertex of the parabola through the peak and its
    // neighbours. The 3 x 3 smoothing leaves the peak round, where the
    // parabola's phase bias (~0.01 px) is below the centroid's (~0.03 px,
    // depending on where the 0.5 px samples fall on the edge).
    const float b = d[i];
    const double den = d[i - 1] - 2.0 * d[i] + d[i + 1];
    const double off = den < 0 ? std::clamp(0.5 * (d[i - 1] - d[i + 1]) / den, -0.5, 0.5) : 0.0;
    e.rho = lo + (i + off - 2) * kStep;
    e.strength = b;
    e.found = true;
    break;
  }
  return e;
}

// Weighted algebraic (Kasa) circle fit of the used points, centred on (ox, oy).
bool kasa_fit(const double* px, const double* py, const double* w, const char* use, int n, double ox, double oy,
              double& fx, double& fy, double& fr) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int m = 0;
  for (int k = 0; k < n; ++k) {
    if (!use[k]) continue;
    const double x = px[k] - ox, y = py[k] - oy;
    const Eigen::Vector3d row(x, y, 1.0);
    A.noalias() += w[k] * row * row.transpose();
    b.noalias() -= w[k] * (x * x + y * y) * row;
    ++m;
  }
  if (m < 6) return false;
  // Collinear points determine no circle: their scatter (A's second moments
  // about their mean) has a vanishing smaller principal spread (as fit_circle).
  const double sw = A(2, 2), mx = A(0, 2) / sw, my = A(1, 2) / sw;
  const double sxx = A(0, 0) / sw - mx * mx, syy = A(1, 1) / sw - my * my, sxy = A(0, 1) / sw - mx * my;
  const double half_trace = 0.5 * (sxx + syy), gap = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  if (!(half_trace + gap > 0) || !(half_trace - gap > 1e-10 * (half_trace + gap))) return false;
  const Eigen::Vector3d sol = A.ldlt().solve(b);
  const double cx = -sol[0] / 2, cy = -sol[1] / 2, r2 = cx * cx + cy * cy - sol[2];
  if (!(r2 > 0) || !sol.allFinite()) return false;
  fx = ox + cx;
  fy = oy + cy;
  fr = std::sqrt(r2);
  return true;
}

double median_in_place(double* v, int n) {
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}

}  // namespace

void guided_image(const cv::Mat& image, GuidedState& s) { cv::GaussianBlur(image, s.smooth, cv::Size(3, 3), 0); }

namespace {

template <class T>
Candidate refine_near_in(const cv::Mat& f, const Candidate& expected, int edge_sign, const DetectParams& p,
                         double level_scale) {
  const int n = p.n_rays;
  thread_local std::vector<double> cs, sn, px, py, w, strength, res;
  thread_local std::vector<char> use;
  if (static_cast<int>(cs.size()) != n) {
    cs.resize(n);
    sn.resize(n);
    for (int k = 0; k < n; ++k) {
      cs[k] = std::cos(2 * M_PI * k / n);
      sn[k] = std::sin(2 * M_PI * k / n);
    }
    px.resize(n);
    py.resize(n);
    w.resize(n);
    strength.resize(n);
    res.resize(n);
    use.resize(n);
  }
  Candidate out = expected;
  out.ok = false;
  const double rho_a = (1 - p.edge_search_frac) * p.r_min_px, rho_b = (1 + p.edge_search_frac) * p.r_max_px;
  const double scale = std::max(1.0, expected.r / 12.0);
  // +-2 px: the expected radius is the track's own, and its expected centre
  // is off by a fraction of a pixel at camera frame rates (else: lost, and
  // found again by the search of unexplained pixels).
  const double half_window = 2.0 * scale, outlier_px = p.edge_outlier_px * scale;
  double cx = expected.x, cy = expected.y, cr = std::clamp(expected.r, p.r_min_px, p.r_max_px);
  double fx = cx, fy = cy, fr = cr, rms = 0, typical = 0;
  const View<T> view = view_of<T>(f);
  // An edge weaker than 0.2% of the full scale per px is no edge (a flat
  // patch's rounding); real outlines are ~100x stronger.
  const auto min_strength = static_cast<float>(kMinEdgeOfFullScale / level_scale);
  int n_inside = 0;
  for (int round = 0; round < 2; ++round) {
    const double lo = std::max(rho_a, cr - half_window), hi = std::min(rho_b, cr + half_window);
    if (!(hi > lo + 1.0)) return out;
    n_inside = 0;
    int n_found = 0;
    for (int k = 0; k < n; ++k) {
      const Edge e = ray_edge_near(view, cx, cy, cs[k], sn[k], lo, hi, edge_sign, min_strength);
      n_inside += e.inside;
      use[k] = e.found;
      strength[k] = e.found ? e.strength * level_scale : 0;
      if (e.found) {
        px[k] = cx + e.rho * cs[k];
        py[k] = cy + e.rho * sn[k];
        res[n_found++] = strength[k];
      }
    }
    if (n_inside < n / 2 || n_found < 6) return out;
    std::sort(res.begin(), res.begin() + n_found);
    typical = res[n_found * 3 / 4];
    for (int k = 0; k < n; ++k) {
      if (use[k] && strength[k] < p.edge_min_strength_frac * typical) use[k] = 0;
      w[k] = strength[k] * strength[k];
    }
    if (!kasa_fit(px.data(), py.data(), w.data(), use.data(), n, cx, cy, fx, fy, fr)) return out;
    // Trim rays far from the circle (contacts, neighbours), twice, as refine_outline.
    int n_in = 0;
    for (int trim = 0; trim < 2; ++trim) {
      int m = 0;
      for (int k = 0; k < n; ++k)
        if (use[k]) res[m++] = std::abs(std::sqrt((px[k] - fx) * (px[k] - fx) + (py[k] - fy) * (py[k] - fy)) - fr);
      if (m < 6) return out;
      const double thr = std::clamp(3.5 * 1.4826 * median_in_place(res.data(), m), 0.3 * scale, outlier_px);
      n_in = 0;
      rms = 0;
      for (int k = 0; k < n; ++k) {
        if (!use[k]) continue;
        const double d = std::abs(std::sqrt((px[k] - fx) * (px[k] - fx) + (py[k] - fy) * (py[k] - fy)) - fr);
        if (d > thr) {
          use[k] = 0;
        } else {
          ++n_in;
          rms += d * d;
        }
      }
      if (n_in < 6) return out;
      if (!kasa_fit(px.data(), py.data(), w.data(), use.data(), n, fx, fy, fx, fy, fr)) return out;
    }
    rms = std::sqrt(rms / n_in);
    const double moved = std::hypot(fx - cx, fy - cy);
    cx = fx;
    cy = fy;
    cr = fr;
    // Edge points off-normal rays still lie on the outline (to second order in
    // moved / r): recast only when the expected centre was far off.
    if (moved < 1.0) break;
  }
  // The centre may not wander off the expected disk; the radius stays in range.
  if (std::hypot(fx - expected.x, fy - expected.y) > 0.5 * expected.r || fr < rho_a || fr > rho_b) return out;
  int consistent = 0, m = 0;
  for (int k = 0; k < n; ++k) {
    if (use[k]) res[m++] = strength[k];
    if (strength[k] >= 0.3 * typical &&
        std::abs(std::sqrt((px[k] - fx) * (px[k] - fx) + (py[k] - fy) * (py[k] - fy)) - fr) <= outlier_px)
      ++consistent;
  }
  out.x = fx;
  out.y = fy;
  out.r = fr;
  out.contrast = median_in_place(res.data(), m);
  const double rel_rms = rms / scale;
  out.quality = (static_cast<double>(consistent) / n_inside) / (1.0 + rel_rms * rel_rms);
  out.ok = true;
  return out;
}

}  // namespace

Candidate refine_near(const cv::Mat& image, const Candidate& expected, int edge_sign, const DetectParams& p,
                      double level_scale) {
  switch (image.depth()) {
    case CV_8U: return refine_near_in<std::uint8_t>(image, expected, edge_sign, p, level_scale);
    case CV_16U: return refine_near_in<std::uint16_t>(image, expected, edge_sign, p, level_scale);
    case CV_32F: return refine_near_in<float>(image, expected, edge_sign, p, level_scale);
    default: break;
  }
  Candidate out = expected;
  out.ok = false;
  return out;
}

namespace {

// The half-resolution 8-bit frame the particle-like mask is taken from.
void half_frame(const cv::Mat& image, GuidedState& s) {
  cv::resize(image, s.half_native, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  if (s.half_native.depth() == CV_8U && s.full_scale == 255)
    s.half = s.half_native;
  else
    s.half_native.convertTo(s.half, CV_8U, 255.0 / s.full_scale);
}

}  // namespace

void learn_guided(const cv::Mat& image, const OutlineStage& stage, const DetectParams& p, GuidedState& s) {
  double mx = 0;
  cv::minMaxLoc(image, nullptr, &mx);
  s.full_scale = mx > 0 ? mx : 1.0;
  half_frame(image, s);
  cv::Mat binary;
  s.threshold = cv::threshold(s.half, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  s.edge_sign = stage.edge_sign;
  s.polarity = stage.polarity;
  s.hole_test = stage.hole_test;
  // The typical edge strength of the guided refinement, on this frame's
  // disks: weak-contrast candidates (texture, gaps) are judged against it, as
  // the full pass judges its own against its median.
  guided_image(image, s);
  std::vector<double> contrasts;
  const std::size_t step = std::max<std::size_t>(1, stage.accepted.size() / 200);
  for (std::size_t k = 0; k < stage.accepted.size(); k += step) {
    const Candidate c = refine_near(s.smooth, stage.accepted[k], s.edge_sign, p, 1.0 / s.full_scale);
    if (c.ok) contrasts.push_back(c.contrast);
  }
  s.reference_contrast = contrasts.empty() ? 0.0 : median_in_place(contrasts.data(), static_cast<int>(contrasts.size()));
  s.ready = true;
  s.frames_since_full = 0;
  s.force_full = false;
}

std::vector<Candidate> detect_guided_frame(const cv::Mat& image, const std::vector<Detection>& expected,
                                           const DetectParams& p, GuidedState& s) {
  guided_image(image, s);
  // The expected disks in contiguous chunks, one per thread, joined in chunk
  // order: the result does not depend on which thread ran which chunk.
  const int chunks = s.pool ? s.pool->size() : 1;
  s.chunk_found.resize(static_cast<std::size_t>(chunks));
  s.chunk_lost.assign(static_cast<std::size_t>(chunks), 0);
  const std::function<void(int)> refine_chunk = [&](int t) {
    auto& out = s.chunk_found[static_cast<std::size_t>(t)];
    out.clear();
    const std::size_t n = expected.size(), begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(chunks),
                      end = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(chunks);
    for (std::size_t k = begin; k < end; ++k) {
      const Detection& e = expected[k];
      if (!std::isfinite(e.x) || !std::isfinite(e.y) || !std::isfinite(e.r)) continue;
      Candidate c;
      c.x = e.x;
      c.y = e.y;
      c.r = std::clamp(e.r, p.r_min_px, p.r_max_px);
      const Candidate r = refine_near(s.smooth, c, s.edge_sign, p, 1.0 / s.full_scale);
      // Weak-contrast fits are texture or gaps, not disks (as the full pass).
      if (r.ok && r.quality >= p.min_quality && r.contrast >= 0.25 * s.reference_contrast)
        out.push_back(r);
      else
        ++s.chunk_lost[static_cast<std::size_t>(t)];
    }
  };
  if (s.pool)
    s.pool->run(refine_chunk);
  else
    refine_chunk(0);
  std::vector<Candidate> found;
  found.reserve(expected.size() + 16);
  std::int64_t lost = 0;
  for (int t = 0; t < chunks; ++t) {
    found.insert(found.end(), s.chunk_found[static_cast<std::size_t>(t)].begin(), s.chunk_found[static_cast<std::size_t>(t)].end());
    lost += s.chunk_lost[static_cast<std::size_t>(t)];
  }

  // Particle-like pixels no refined disk explains: new or lost particles.
  half_frame(image, s);
  cv::threshold(s.half, s.particle_like, s.threshold, 255,
                s.polarity == Polarity::DarkOnBright ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
  for (const auto& c : found)
    cv::circle(s.particle_like, cv::Point(static_cast<int>(std::lround(8 * c.x / 2)), static_cast<int>(std::lround(8 * c.y / 2))),
               static_cast<int>(std::lround(8 * (c.r + 1.5) / 2)), cv::Scalar(0), cv::FILLED, cv::LINE_8, 3);
  cv::erode(s.particle_like, s.eroded, cv::Mat());  // slivers along refined outlines are not particles
  // Half-resolution px: a third of a disk (eroded). A grain less than about
  // half in view (entering through the border) cannot be fitted yet; it is
  // tried again in the next frames as it comes in.
  const double min_area = 0.35 * M_PI * 0.25 * p.r_min_px * p.r_min_px;
  std::vector<Candidate> fresh;
  if (cv::countNonZero(s.eroded) >= min_area) {
    const int n = cv::connectedComponentsWithStats(s.eroded, s.labels, s.stats, s.centroids, 8, CV_32S);
    DetectParams pc = p;  // the crop: same detection, decisions of the full pass
    pc.normalise_background = false;  // too small a crop to estimate the illumination
    pc.second_pass = false;
    pc.outline_edge = s.edge_sign > 0 ? OutlineEdge::Rising : OutlineEdge::Falling;
    if (s.hole_test)
      pc.polarity = s.polarity;
    else
      pc.hole_test_min_agreement = 1.01;
    const int pad = static_cast<int>(std::ceil(p.r_max_px + 4));
    // Full-resolution px: a blob whose centroid is this close to the frame's
    // border is a grain with its centre outside or at the edge (a half disk's
    // centroid lies 0.42 r from its cut): not fittable yet, tried again as it
    // comes in.
    const double border = 0.5 * p.r_min_px;
    for (int k = 1; k < n; ++k) {
      if (s.stats.at<int>(k, cv::CC_STAT_AREA) < min_area) continue;
      const double bx = 2 * s.centroids.at<double>(k, 0) + 0.5, by = 2 * s.centroids.at<double>(k, 1) + 0.5;
      if (bx < border || by < border || bx > image.cols - 1 - border || by > image.rows - 1 - border) continue;
      cv::Rect box(2 * s.stats.at<int>(k, cv::CC_STAT_LEFT) - pad, 2 * s.stats.at<int>(k, cv::CC_STAT_TOP) - pad,
                   2 * s.stats.at<int>(k, cv::CC_STAT_WIDTH) + 2 * pad, 2 * s.stats.at<int>(k, cv::CC_STAT_HEIGHT) + 2 * pad);
      box &= cv::Rect(0, 0, image.cols, image.rows);
      if (box.width < 2 * p.r_max_px + 4 || box.height < 2 * p.r_max_px + 4) continue;
      const cv::Mat crop = image(box);
      ++s.report.searched;
      for (Candidate c : outline_stage(prepare(crop, pc), pc, {}).accepted) {
        c.x += box.x;
        c.y += box.y;
        fresh.push_back(c);
      }
    }
  }
  const std::size_t n_refined = found.size();
  found.insert(found.end(), fresh.begin(), fresh.end());
  found = suppress_overlaps(std::move(found), p.min_dist_frac * 2.0 * p.r_min_px, p.max_overlap_frac);

  s.report.guided_frames += 1;
  s.report.refined += static_cast<std::int64_t>(n_refined);
  s.report.lost += lost;
  s.report.found_new += static_cast<std::int64_t>(found.size() > n_refined ? found.size() - n_refined : 0);
  // Many lost at once (a jump, a flash, a wrong prediction): detect afresh next frame.
  s.force_full = lost > std::max<std::int64_t>(5, static_cast<std::int64_t>(0.1 * static_cast<double>(expected.size())));
  return found;
}

}  // namespace ptv::imaging::detail
