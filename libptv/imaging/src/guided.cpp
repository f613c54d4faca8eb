// Track-guided frames (DetectParams::full_detect_every > 0, mode fast).
//
// A full detection (Hough + outline) costs ~0.1 ms per disk, mostly in the
// outline's wide search and its Gauss-Newton fits. Between full detections a
// particle's track already says where it is to a fraction of a pixel at
// 500 fps, so:
//   - each expected disk is refined in a narrow window around its expected
//     outline (refine_near: ~3 us per disk with 24 rays);
//   - new particles (entering the view, or lost by a track) are looked for
//     only where the frame, at half resolution and thresholded between the
//     disks' and the background's grey levels, shows particle-like pixels that
//     no refined disk covers; each such blob gets the full detection on a crop.
// The caller (Detector) runs a full detection every full_detect_every frames,
// when nothing is expected, and after a frame that lost many particles.
#include "guided.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <span>
#include <type_traits>

#include <opencv2/imgproc.hpp>

#include "ptv/core/order_stats.hpp"
#include "ptv/core/units.hpp"

namespace ptv::imaging::detail {

namespace {

constexpr double kStep = 0.5;  // px between profile samples (as refine_outline)
constexpr double kMinEdgeOfFullScale = 0.002;  // per px
constexpr int kMaxSamples = 64;  // per ray
constexpr int kMaxRays = 360;    // DetectParams::n_rays' bound (validate)
// The +-1 px first window is used where it reproduces the +-2 px window's
// centres to this rms on the full pass's disks (px; see learn_guided).
constexpr double kNarrowWindowAgreementPx = 0.02;

// How a frame of pixel type T is sampled along a ray. Integer frames use
// fixed point: positions with 16 fractional bits (the 0.5 px steps along a
// ray stay exact to 2^-16 px over its length), bilinear weights with 8 bits
// (1/256 px), so a sample is the grey level x 65536 as an integer, with no
// float conversion in the ~300 samples per disk. Float frames interpolate in
// float.
template <class T>
struct Sampling {
  static constexpr bool fixed = std::is_integral_v<T>;
  using Value = std::conditional_t<!fixed, float, std::conditional_t<sizeof(T) == 1, std::int32_t, std::int64_t>>;
  static constexpr double scale = fixed ? 65536.0 : 1.0;  // sample units per grey level
};

// Nearest integer of a value well inside int32's range (inlined, unlike std::lround).
inline std::int32_t round_to_int(double v) {
  return v >= 0 ? static_cast<std::int32_t>(v + 0.5) : -static_cast<std::int32_t>(-v + 0.5);
}

// A frame as plain pointer arithmetic: the sampling below runs ~10^6 times
// per frame, and cv::Mat's accessors are not all inlined. T is the frame's
// own pixel type (8 or 16 bits, or float): a 0.7 MB 8-bit frame stays in
// cache where its 2.9 MB float copy would not.
template <class T>
struct View {
  const T* data;
  std::size_t stride;  // elements per row
  double max_x, max_y;  // cols - 1, rows - 1
};

template <class T>
View<T> view_of(const cv::Mat& f) {
  return {f.ptr<T>(0), f.step1(), f.cols - 1.0, f.rows - 1.0};
}

// n samples from (x0, y0) in steps (dx, dy), all inside [0, cols - 1) x [0, rows - 1).
template <class T>
void sample_ray(const View<T>& f, double x0, double y0, double dx, double dy, int n,
                typename Sampling<T>::Value* out) {
  using V = typename Sampling<T>::Value;
  // Fixed point holds positions below 2^15 px (int32, 16 fractional bits).
  if (Sampling<T>::fixed && f.max_x < 32000 && f.max_y < 32000) {
    constexpr double one = 65536.0;  // 1 px
    std::int32_t x = round_to_int(x0 * one), y = round_to_int(y0 * one);
    const std::int32_t sx = round_to_int(dx * one), sy = round_to_int(dy * one);
    for (int i = 0; i < n; ++i, x += sx, y += sy) {
      const T* r0 = f.data + static_cast<std::size_t>(y >> 16) * f.stride + (x >> 16);
      const T* r1 = r0 + f.stride;
      const V a = (x >> 8) & 255, b = (y >> 8) & 255;
      const V top = static_cast<V>(r0[0]) * (256 - a) + static_cast<V>(r0[1]) * a;
      const V bottom = static_cast<V>(r1[0]) * (256 - a) + static_cast<V>(r1[1]) * a;
      out[i] = top * (256 - b) + bottom * b;
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const double x = x0 + i * dx, y = y0 + i * dy;
      const int j = static_cast<int>(x), k = static_cast<int>(y);
      const float a = static_cast<float>(x - j), b = static_cast<float>(y - k);
      const T* r0 = f.data + static_cast<std::size_t>(k) * f.stride + j;
      const T* r1 = r0 + f.stride;
      const float v = (1 - b) * ((1 - a) * static_cast<float>(r0[0]) + a * static_cast<float>(r0[1])) +
                      b * ((1 - a) * static_cast<float>(r1[0]) + a * static_cast<float>(r1[1]));
      out[i] = static_cast<V>(Sampling<T>::fixed ? std::lround(v * Sampling<T>::scale) : v);
    }
  }
}

struct Edge {
  double rho = 0, strength = 0;  // px from the ray's origin; grey levels per px
  bool found = false, inside = false;
};

// The outermost derivative peak of our sign at least half as strong as the
// strongest in [lo, hi] along one ray, at sub-sample precision (vertex of the
// parabola through the peak and its neighbours), as refine_outline's narrow
// rounds find it. n_samples (<= kMaxSamples): profile samples from lo - 2 steps,
// covering [lo, hi] and two more on each side. min_strength: grey levels per px.
template <class T>
Edge ray_edge_near(const View<T>& f, double cx, double cy, double c, double s, double lo, double hi, int n_samples,
                   int sign, double min_strength) {
  using V = typename Sampling<T>::Value;
  std::array<V, kMaxSamples> prof, d;  // not zeroed: every element read is written first
  Edge e;
  int n = n_samples;
  const double x0 = cx + (lo - 2 * kStep) * c, y0 = cy + (lo - 2 * kStep) * s, dx = kStep * c, dy = kStep * s;
  // The samples inside the frame: all when both ends are (the segment is
  // convex), else up to the first one outside. A sample needs its 2 x 2 cell,
  // so x < cols - 1, with a margin for the fixed point's rounding.
  auto in_frame = [&](int i) {
    const double x = x0 + i * dx, y = y0 + i * dy;
    return x >= 0 && y >= 0 && x < f.max_x - 1e-3 && y < f.max_y - 1e-3;
  };
  if (!in_frame(0)) return e;
  if (!in_frame(n - 1)) {
    int m = 1;
    while (m < n && in_frame(m)) ++m;
    n = m;
  }
  if (n < 7 || lo + (n - 3) * kStep < 0.5 * (lo + hi)) return e;  // cut short before the expected edge
  sample_ray(f, x0, y0, dx, dy, n, prof.data());
  e.inside = true;
  for (int i = 1; i + 1 < n; ++i) d[i] = sign * (prof[i + 1] - prof[i - 1]);
  V strongest = 0;
  for (int i = 2; i + 2 < n; ++i)
    if (d[i] > 0 && d[i] >= d[i - 1] && d[i] > d[i + 1]) strongest = std::max(strongest, d[i]);
  // d is the difference over two samples (2 kStep px), in sample units.
  const double to_grey_per_px = 1.0 / (Sampling<T>::scale * 2 * kStep);
  if (!(strongest * to_grey_per_px > min_strength)) return e;
  for (int i = n - 3; i >= 2; --i) {
    if (!(2 * d[i] >= strongest && d[i] >= d[i - 1] && d[i] > d[i + 1])) continue;
    // The 3 x 3 smoothing leaves the peak round, where the parabola's phase
    // bias (~0.01 px) is below the centroid's (~0.03 px, depending on where
    // the 0.5 px samples fall on the edge).
    const double den = static_cast<double>(d[i - 1]) - 2.0 * d[i] + d[i + 1];
    const double off = den < 0 ? std::clamp(0.5 * static_cast<double>(d[i - 1] - d[i + 1]) / den, -0.5, 0.5) : 0.0;
    e.rho = lo + (i + off - 2) * kStep;
    e.strength = d[i] * to_grey_per_px;
    e.found = true;
    break;
  }
  return e;
}

// Weighted algebraic (Kasa) circle fit of the used points, centred on (ox, oy):
// x^2 + y^2 + D x + E y + F = 0 in least squares, its 3 x 3 normal equations
// solved by cofactors (the fit runs 3 times per disk).
bool kasa_fit(const double* px, const double* py, const double* w, const char* use, int n, double ox, double oy,
              double& fx, double& fy, double& fr) {
  double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, sz = 0, sxz = 0, syz = 0;
  int m = 0;
  for (int k = 0; k < n; ++k) {
    if (!use[k]) continue;
    const double x = px[k] - ox, y = py[k] - oy, z = x * x + y * y, wk = w[k];
    s += wk;
    sx += wk * x;
    sy += wk * y;
    sxx += wk * x * x;
    sxy += wk * x * y;
    syy += wk * y * y;
    sz += wk * z;
    sxz += wk * x * z;
    syz += wk * y * z;
    ++m;
  }
  if (m < 6 || !(s > 0)) return false;
  // Collinear points determine no circle: their scatter (second moments about
  // their mean) has a vanishing smaller principal spread (as fit_circle).
  const double mx = sx / s, my = sy / s;
  const double cxx = sxx / s - mx * mx, cyy = syy / s - my * my, cxy = sxy / s - mx * my;
  const double half_trace = 0.5 * (cxx + cyy), gap = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  if (!(half_trace + gap > 0) || !(half_trace - gap > 1e-10 * (half_trace + gap))) return false;
  // [sxx sxy sx; sxy syy sy; sx sy s] (D, E, F) = -(sxz, syz, sz)
  const double a00 = syy * s - sy * sy, a01 = sx * sy - sxy * s, a02 = sxy * sy - syy * sx;
  const double a11 = sxx * s - sx * sx, a12 = sxy * sx - sxx * sy, a22 = sxx * syy - sxy * sxy;
  const double det = sxx * a00 + sxy * a01 + sx * a02;
  if (!(std::abs(det) > 0)) return false;
  const double D = -(a00 * sxz + a01 * syz + a02 * sz) / det;
  const double E = -(a01 * sxz + a11 * syz + a12 * sz) / det;
  const double F = -(a02 * sxz + a12 * syz + a22 * sz) / det;
  const double cx = -D / 2, cy = -E / 2, r2 = cx * cx + cy * cy - F;
  if (!(r2 > 0) || !std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(r2)) return false;
  fx = ox + cx;
  fy = oy + cy;
  fr = std::sqrt(r2);
  return true;
}

// The k-th smallest of v[0..n) (v reordered). A disk has a few dozen rays and
// needs such a rank (the upper quartile): insertion sort beats nth_element's set-up there.
double select_in_place(double* v, int n, int k) {
  if (n > 48) {
    std::nth_element(v, v + k, v + n);
    return v[k];
  }
  for (int i = 1; i < n; ++i) {
    const double x = v[i];
    int j = i;
    for (; j > 0 && v[j - 1] > x; --j) v[j] = v[j - 1];
    v[j] = x;
  }
  return v[k];
}

}  // namespace

void guided_image(const cv::Mat& image, GuidedState& s) { cv::GaussianBlur(image, s.smooth, cv::Size(3, 3), 0); }

namespace {

// The rays' directions (cos, sin interleaved) for n rays, computed once per
// thread and ray count.
const double* ray_directions(int n) {
  thread_local std::vector<double> directions;
  if (static_cast<int>(directions.size()) != 2 * n) {
    directions.resize(2 * static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      directions[2 * k] = std::cos(2 * units::pi * k / n);
      directions[2 * k + 1] = std::sin(2 * units::pi * k / n);
    }
  }
  return directions.data();
}

// What refine_near_in's rays found, per ray: edge point (px), weight, edge
// strength, distance to the fitted circle, used; res: scratch for ranks. Not
// zeroed: written before read.
struct RayEdges {
  std::array<double, kMaxRays> px, py, w, strength, dist, res;
  std::array<char, kMaxRays> use;
};

// The rays of one disk: n directions from its centre, the edge of sign
// edge_sign at least min_strength (grey levels per px) sought along each;
// strengths are kept as grey levels x level_scale per px.
struct RayFan {
  int n;
  const double* dir;
  int edge_sign;
  double min_strength, level_scale, min_strength_frac;
};

// One round's edges from the centre (cx, cy), searched in [lo, hi] px; rays
// whose edge is weaker than min_strength_frac of the upper quartile (`typical`)
// are not used, the others weighted by strength^2. False when fewer than half
// the rays lie inside the frame or fewer than 6 find an edge.
template <class T>
bool find_edges(const View<T>& view, const RayFan& fan, double cx, double cy, double lo, double hi, RayEdges& r,
                int& n_inside, double& typical) {
  const int n = fan.n;
  const int n_samples = std::min(kMaxSamples, static_cast<int>(std::ceil((hi - lo) / kStep)) + 5);
  n_inside = 0;
  int n_found = 0;
  for (int k = 0; k < n; ++k) {
    const double c = fan.dir[2 * k], s = fan.dir[2 * k + 1];
    const Edge e = ray_edge_near(view, cx, cy, c, s, lo, hi, n_samples, fan.edge_sign, fan.min_strength);
    n_inside += e.inside;
    r.use[k] = e.found;
    r.strength[k] = e.found ? e.strength * fan.level_scale : 0;
    if (e.found) {
      r.px[k] = cx + e.rho * c;
      r.py[k] = cy + e.rho * s;
      r.res[n_found++] = r.strength[k];
    }
  }
  if (n_inside < n / 2 || n_found < 6) return false;
  typical = select_in_place(r.res.data(), n_found, n_found * 3 / 4);  // the upper quartile of the edge strengths
  for (int k = 0; k < n; ++k) {
    if (r.use[k] && r.strength[k] < fan.min_strength_frac * typical) r.use[k] = 0;
    r.w[k] = r.strength[k] * r.strength[k];
  }
  return true;
}

// |distance to the circle (x, y, r) - r| of every used ray, in r.dist and
// r.res (packed); returns how many.
int circle_distances(RayEdges& e, int n, double x, double y, double r) {
  int m = 0;
  for (int k = 0; k < n; ++k)
    if (e.use[k])
      e.res[m++] = e.dist[k] =
          std::abs(std::sqrt((e.px[k] - x) * (e.px[k] - x) + (e.py[k] - y) * (e.py[k] - y)) - r);
  return m;
}

// The circle (fx, fy, fr) through the used edge points, centred on (ox, oy)
// for conditioning, then the rays far from it (contacts, neighbours) trimmed
// and the circle refitted, twice, as refine_outline; rms: the last trim's
// (px). False when a fit fails or fewer than 6 points stay.
bool fit_trimmed_circle(RayEdges& e, int n, double ox, double oy, double scale, double outlier_px, double& fx,
                        double& fy, double& fr, double& rms) {
  if (!kasa_fit(e.px.data(), e.py.data(), e.w.data(), e.use.data(), n, ox, oy, fx, fy, fr)) return false;
  for (int trim = 0; trim < 2; ++trim) {
    if (circle_distances(e, n, fx, fy, fr) < 6) return false;
    const Trim t = mad_trim(e.dist.data(), e.use.data(), n, 0.3 * scale, outlier_px, e.res.data());
    rms = t.rms_px;
    if (t.kept < 6) return false;
    if (!kasa_fit(e.px.data(), e.py.data(), e.w.data(), e.use.data(), n, fx, fy, fx, fy, fr)) return false;
  }
  return true;
}

// The refined disk from the final circle: its contrast, the median edge
// strength of the used rays; its quality, the share of the rays inside the
// frame whose edge is strong (>= 0.3 typical) and on the circle (within
// outlier_px), lowered by the fit's rms relative to `scale`.
Candidate refined_disk(RayEdges& e, int n, int n_inside, double fx, double fy, double fr, double typical,
                       double outlier_px, double rms, double scale, const Candidate& expected) {
  int consistent = 0, m = 0;
  for (int k = 0; k < n; ++k) {
    if (e.use[k]) e.res[m++] = e.strength[k];
    // Rays without an edge have strength 0 and px, py of an earlier round: not counted.
    if (e.strength[k] > 0 && e.strength[k] >= 0.3 * typical &&
        std::abs(std::sqrt((e.px[k] - fx) * (e.px[k] - fx) + (e.py[k] - fy) * (e.py[k] - fy)) - fr) <= outlier_px)
      ++consistent;
  }
  Candidate out = expected;
  out.x = fx;
  out.y = fy;
  out.r = fr;
  out.contrast = median_high_in_place(std::span<double>(e.res.data(), static_cast<std::size_t>(m)));
  const double rel_rms = rms / scale;
  out.quality = (static_cast<double>(consistent) / n_inside) / (1.0 + rel_rms * rel_rms);
  out.ok = true;
  return out;
}

template <class T>
Candidate refine_near_in(const cv::Mat& f, const Candidate& expected, int edge_sign, const DetectParams& p,
                         double level_scale, double window_px) {
  Candidate lost = expected;
  lost.ok = false;
  const int n = p.n_rays;
  if (n > kMaxRays) return lost;
  // An edge weaker than 0.2% of the full scale per px is no edge (a flat
  // patch's rounding); real outlines are ~100x stronger. Grey levels per px.
  const RayFan fan{n, ray_directions(n), edge_sign, kMinEdgeOfFullScale / level_scale, level_scale,
                   p.edge_min_strength_frac};
  RayEdges edges;
  const double rho_a = (1 - p.edge_search_frac) * p.r_min_px, rho_b = (1 + p.edge_search_frac) * p.r_max_px;
  const double scale = std::max(1.0, expected.r / 12.0);
  const double half_window = window_px * scale, outlier_px = p.edge_outlier_px * scale;
  double cx = expected.x, cy = expected.y, cr = std::clamp(expected.r, p.r_min_px, p.r_max_px);
  double fx = cx, fy = cy, fr = cr, rms = 0, typical = 0;
  const View<T> view = view_of<T>(f);
  int n_inside = 0;
  for (int round = 0; round < 2; ++round) {
    const double lo = std::max(rho_a, cr - half_window), hi = std::min(rho_b, cr + half_window);
    if (!(hi > lo + 1.0)) return lost;
    if (!find_edges(view, fan, cx, cy, lo, hi, edges, n_inside, typical)) return lost;
    if (!fit_trimmed_circle(edges, n, cx, cy, scale, outlier_px, fx, fy, fr, rms)) return lost;
    const double moved = std::sqrt((fx - cx) * (fx - cx) + (fy - cy) * (fy - cy));
    cx = fx;
    cy = fy;
    cr = fr;
    // Edge points off-normal rays still lie on the outline (to second order in
    // moved / r): recast only when the expected centre was far off.
    if (moved < 1.0) break;
  }
  // The centre may not wander off the expected disk; the radius stays in range.
  if ((fx - expected.x) * (fx - expected.x) + (fy - expected.y) * (fy - expected.y) > 0.25 * expected.r * expected.r ||
      fr < rho_a || fr > rho_b)
    return lost;
  return refined_disk(edges, n, n_inside, fx, fy, fr, typical, outlier_px, rms, scale, expected);
}

}  // namespace

Candidate refine_near(const cv::Mat& image, const Candidate& expected, int edge_sign, const DetectParams& p,
                      double level_scale, bool narrow_first) {
  // The edge is searched within +-1 px of the expected outline first (nine
  // profile samples per ray instead of thirteen): the expected radius is the
  // track's own, and at camera frame rates its expected centre is off by a
  // fraction of a pixel. Where that fails (a collision, a jump), +-2 px;
  // beyond that the disk is lost here and found again by the search of
  // unexplained pixels. Without narrow_first (soft outlines: learn_guided),
  // +-2 px at once.
  auto refine = [&](double window_px) {
    switch (image.depth()) {
      case CV_8U: return refine_near_in<std::uint8_t>(image, expected, edge_sign, p, level_scale, window_px);
      case CV_16U: return refine_near_in<std::uint16_t>(image, expected, edge_sign, p, level_scale, window_px);
      case CV_32F: return refine_near_in<float>(image, expected, edge_sign, p, level_scale, window_px);
      default: break;
    }
    Candidate out = expected;
    out.ok = false;
    return out;
  };
  if (!narrow_first) return refine(2.0);
  const Candidate narrow = refine(1.0);
  return narrow.ok ? narrow : refine(2.0);
}

namespace {

// Zeroes the pixels of an 8-bit mask whose centres lie within r of (cx, cy)
// (px of the mask): a refined disk explains them. Row spans, not
// cv::circle's polygon: ~1300 disks per frame.
void clear_disk(cv::Mat& mask, double cx, double cy, double r) {
  const int i0 = std::max(0, static_cast<int>(std::ceil(cy - r))), i1 = std::min(mask.rows - 1, static_cast<int>(std::floor(cy + r)));
  for (int i = i0; i <= i1; ++i) {
    const double half = std::sqrt(std::max(0.0, r * r - (i - cy) * (i - cy)));
    const int j0 = std::max(0, static_cast<int>(std::ceil(cx - half))), j1 = std::min(mask.cols - 1, static_cast<int>(std::floor(cx + half)));
    if (j1 >= j0) std::fill_n(mask.ptr<std::uint8_t>(i) + j0, j1 - j0 + 1, std::uint8_t{0});
  }
}

// The half-resolution 8-bit frame the particle-like mask is taken from (its
// pixel (i, j) covers full-resolution pixels 2i..2i+1, 2j..2j+1: centre at
// full-resolution (2j + 0.5, 2i + 0.5)).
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
  guided_image(image, s);
  // On ~200 of this frame's disks: the typical edge strength of the guided
  // refinement (weak-contrast candidates, texture and gaps, are judged
  // against it, as the full pass judges its own against its median); and does
  // the +-1 px first window give the +-2 px window's answer here? On
  // sharp outlines it does (~0.01 px rms from a start 0.5 px off); on soft
  // (defocused) or shaded ones the narrow window cuts the edge's wide
  // derivative peak and moves the centres (0.05-0.5 px): there the guided
  // frames search +-2 px from the start.
  std::vector<double> contrasts;
  double sum_d2 = 0;
  int n_tried = 0;
  const std::size_t step = std::max<std::size_t>(1, stage.accepted.size() / 200);
  for (std::size_t k = 0; k < stage.accepted.size(); k += step) {
    const Candidate c = refine_near(s.smooth, stage.accepted[k], s.edge_sign, p, 1.0 / s.full_scale);
    if (c.ok) contrasts.push_back(c.contrast);
    Candidate start = stage.accepted[k];
    start.x += 0.4;
    start.y -= 0.3;
    const Candidate a = refine_near(s.smooth, start, s.edge_sign, p, 1.0 / s.full_scale, true);
    const Candidate b = refine_near(s.smooth, start, s.edge_sign, p, 1.0 / s.full_scale, false);
    if (!a.ok && !b.ok) continue;
    ++n_tried;
    // One window finds the disk and the other not: counted as 1 px apart.
    sum_d2 += a.ok && b.ok ? (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) : 1.0;
  }
  s.narrow_first = n_tried >= 10 && std::sqrt(sum_d2 / n_tried) <= kNarrowWindowAgreementPx;
  s.report.first_window_px = s.narrow_first ? 1 : 2;
  s.reference_contrast = contrasts.empty() ? 0.0 : median_high_in_place(contrasts);
  s.ready = true;
  s.frames_since_full = 0;
  s.force_full = false;
}

// Items write only their own results, so which thread ran which item does not
// change the frame's detections.
void run_items(ThreadPool* pool, std::size_t n, const std::function<void(std::size_t)>& item) {
  std::atomic<std::size_t> next{0};
  const std::function<void(int)> work = [&](int) {
    for (std::size_t k; (k = next.fetch_add(1, std::memory_order_relaxed)) < n;) item(k);
  };
  if (pool)
    pool->run(work);
  else
    work(0);
}

namespace {

constexpr std::size_t kDisksPerBlock = 64;  // refinement work items: small enough to balance 2 threads

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// The expected disks refined near their expected places (weak-contrast fits
// are texture or gaps, not disks, as the full pass judges them; `lost` counts
// them), and meanwhile s.particle_like from the frame. Work items: the
// particle-like mask's half-resolution frame, and the expected disks in
// blocks, joined in block order.
std::vector<Candidate> refine_expected(const cv::Mat& image, const std::vector<Detection>& expected,
                                       const DetectParams& p, GuidedState& s, std::int64_t& lost) {
  const std::size_t n_blocks = (expected.size() + kDisksPerBlock - 1) / kDisksPerBlock;
  s.block_found.resize(n_blocks);
  s.block_lost.assign(n_blocks, 0);
  run_items(s.pool.get(), 1 + n_blocks, [&](std::size_t item) {
    if (item == 0) {
      half_frame(image, s);
      cv::threshold(s.half, s.particle_like, s.threshold, 255,
                    s.polarity == Polarity::DarkOnBright ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
      return;
    }
    const std::size_t block = item - 1, end = std::min(expected.size(), (block + 1) * kDisksPerBlock);
    auto& out = s.block_found[block];
    out.clear();
    for (std::size_t k = block * kDisksPerBlock; k < end; ++k) {
      const Detection& e = expected[k];
      if (!std::isfinite(e.x) || !std::isfinite(e.y) || !std::isfinite(e.r)) continue;
      Candidate c;
      c.x = e.x;
      c.y = e.y;
      c.r = std::clamp(e.r, p.r_min_px, p.r_max_px);
      const Candidate r = refine_near(s.smooth, c, s.edge_sign, p, 1.0 / s.full_scale, s.narrow_first);
      if (r.ok && r.quality >= p.min_quality && r.contrast >= 0.25 * s.reference_contrast)
        out.push_back(r);
      else
        ++s.block_lost[block];
    }
  });
  std::vector<Candidate> found;
  found.reserve(expected.size() + 16);
  lost = 0;
  for (std::size_t b = 0; b < n_blocks; ++b) {
    found.insert(found.end(), s.block_found[b].begin(), s.block_found[b].end());
    lost += s.block_lost[b];
  }
  return found;
}

// Particle-like pixels no refined disk explains (new or lost particles), as
// boxes (full resolution) around blobs of at least a third of a disk, padded
// to hold the full detection of a disk at their edge.
std::vector<cv::Rect> unexplained_blob_boxes(const cv::Size& frame, const std::vector<Candidate>& found,
                                             const DetectParams& p, GuidedState& s) {
  for (const auto& c : found) clear_disk(s.particle_like, (c.x - 0.5) / 2, (c.y - 0.5) / 2, (c.r + 1.5) / 2);
  cv::erode(s.particle_like, s.eroded, cv::Mat());  // slivers along refined outlines are not particles
  // Half-resolution px: a third of a disk (eroded). A grain less than about
  // half in view (entering through the border) cannot be fitted yet; it is
  // tried again in the next frames as it comes in.
  const double min_area = 0.35 * units::pi * 0.25 * p.r_min_px * p.r_min_px;
  std::vector<cv::Rect> boxes;
  if (cv::countNonZero(s.eroded) < min_area) return boxes;
  const int pad = static_cast<int>(std::ceil(p.r_max_px + 4));
  const int n = cv::connectedComponentsWithStats(s.eroded, s.labels, s.stats, s.centroids, 8, CV_32S);
  // Full-resolution px: a blob whose centroid is this close to the frame's
  // border is a grain with its centre outside or at the edge (a half disk's
  // centroid lies 0.42 r from its cut): not fittable yet, tried again as it
  // comes in.
  const double border = 0.5 * p.r_min_px;
  for (int k = 1; k < n; ++k) {
    if (s.stats.at<int>(k, cv::CC_STAT_AREA) < min_area) continue;
    const double bx = 2 * s.centroids.at<double>(k, 0) + 0.5, by = 2 * s.centroids.at<double>(k, 1) + 0.5;
    if (bx < border || by < border || bx > frame.width - 1 - border || by > frame.height - 1 - border) continue;
    cv::Rect box(2 * s.stats.at<int>(k, cv::CC_STAT_LEFT) - pad, 2 * s.stats.at<int>(k, cv::CC_STAT_TOP) - pad,
                 2 * s.stats.at<int>(k, cv::CC_STAT_WIDTH) + 2 * pad, 2 * s.stats.at<int>(k, cv::CC_STAT_HEIGHT) + 2 * pad);
    box &= cv::Rect(0, 0, frame.width, frame.height);
    if (box.width < 2 * p.r_max_px + 4 || box.height < 2 * p.r_max_px + 4) continue;
    boxes.push_back(box);
  }
  return boxes;
}

// Each box's crop gets the full detection (same decisions as the full pass);
// its disks are appended to `found` in frame coordinates, in box order.
void detect_in_crops(const cv::Mat& image, const std::vector<cv::Rect>& boxes, const DetectParams& p, GuidedState& s,
                     std::vector<Candidate>& found) {
  DetectParams pc = p;
  pc.normalise_background = false;  // too small a crop to estimate the illumination
  pc.second_pass = false;
  pc.outline_edge = s.edge_sign > 0 ? OutlineEdge::Rising : OutlineEdge::Falling;
  if (s.hole_test)
    pc.polarity = s.polarity;
  else
    pc.hole_test_min_agreement = 1.01;
  s.crop_found.resize(boxes.size());
  run_items(s.pool.get(), boxes.size(), [&](std::size_t k) {
    auto& out = s.crop_found[k];
    out = outline_stage(prepare(image(boxes[k]), pc), pc, {}).accepted;
    for (Candidate& c : out) {
      c.x += boxes[k].x;
      c.y += boxes[k].y;
    }
  });
  for (std::size_t k = 0; k < boxes.size(); ++k) found.insert(found.end(), s.crop_found[k].begin(), s.crop_found[k].end());
}

}  // namespace

std::vector<Candidate> detect_guided_frame(const cv::Mat& image, const std::vector<Detection>& expected,
                                           const DetectParams& p, GuidedState& s) {
  auto started = Clock::now();
  guided_image(image, s);
  std::int64_t lost = 0;
  std::vector<Candidate> found = refine_expected(image, expected, p, s, lost);
  s.report.refine_s += seconds_since(started);
  started = Clock::now();

  const std::vector<cv::Rect> boxes = unexplained_blob_boxes(image.size(), found, p, s);
  s.report.search_s += seconds_since(started);
  started = Clock::now();

  const std::size_t n_refined = found.size();
  detect_in_crops(image, boxes, p, s, found);
  s.report.searched += static_cast<std::int64_t>(boxes.size());
  s.report.crops_s += seconds_since(started);
  started = Clock::now();

  found = suppress_overlaps(std::move(found), p.min_dist_frac * 2.0 * p.r_min_px, p.max_overlap_frac);
  s.report.merge_s += seconds_since(started);

  count_guided_frame(s, expected.size(), n_refined, found.size(), lost);
  return found;
}

void count_guided_frame(GuidedState& s, std::size_t expected, std::size_t refined, std::size_t found,
                        std::int64_t lost) {
  s.report.guided_frames += 1;
  s.report.refined += static_cast<std::int64_t>(refined);
  s.report.lost += lost;
  s.report.found_new += static_cast<std::int64_t>(found > refined ? found - refined : 0);
  // Many lost at once (a jump, a flash, a wrong prediction): detect afresh next frame.
  s.force_full = lost > std::max<std::int64_t>(5, static_cast<std::int64_t>(0.1 * static_cast<double>(expected)));
}

}  // namespace ptv::imaging::detail
