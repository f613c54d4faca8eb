// Outline refinement: the disk's outer edge along rays, then a robust circle fit.
//
// Rays are cast from the current centre. Along each ray the radial profile of
// the smoothed image is sampled every 0.5 px; the edge is the strongest local
// local maximum of (edge_sign * d I / d rho) in the search window that is at
// least half as strong as the strongest, located to sub-sample precision by
// the centroid of the derivative peak. edge_sign is the frame's sign of the
// intensity change going outward across the outline (+1: darker inside), so a
// neighbour's near edge (opposite sign) is never taken for ours. Rays into a
// contact with a touching neighbour have no (or a weak) edge: weak edges are
// dropped, and the circle fit trims rays whose edge is far from the fitted
// circle (neighbour edges, highlights, contacts). Two more rounds re-cast the
// rays from the fitted centre with a narrower window, so rays cross the edge
// at right angles.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <span>

#include <Eigen/Dense>

#include "internal.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/units.hpp"

namespace ptv::imaging::detail {

CircleFit fit_circle(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& w, const std::vector<char>& use,
                     const CircleFit& start) {
  CircleFit f = start;
  f.ok = false;  // a copy of the start is returned by every early exit: never as a success
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!use[i] || !(w[i] > 0)) continue;
    const double x = pts[i].x() - start.x, y = pts[i].y() - start.y;  // centred for conditioning
    const Eigen::Vector3d row(x, y, 1.0);
    A += w[i] * row * row.transpose();
    b += w[i] * row * (-(x * x + y * y));
    ++n;
  }
  if (n < 6) return f;
  // Collinear (or coincident) points determine no circle: their scatter has a
  // vanishing smallest principal spread (A's top-left block is the weighted
  // second moments, A(2, 2) the total weight, A(0..1, 2) the first moments).
  const Eigen::Vector2d mean = A.block<2, 1>(0, 2) / A(2, 2);
  const Eigen::Matrix2d scatter = A.block<2, 2>(0, 0) / A(2, 2) - mean * mean.transpose();
  const Eigen::Vector2d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvalues();
  if (!(spread[1] > 0) || !(spread[0] > 1e-10 * spread[1])) return f;
  const auto ldlt = A.ldlt();
  if (ldlt.info() != Eigen::Success) return f;
  const Eigen::Vector3d sol = ldlt.solve(b);
  double cx = -sol[0] / 2, cy = -sol[1] / 2;
  const double r2 = cx * cx + cy * cy - sol[2];
  if (!(r2 > 0) || !std::isfinite(r2)) return f;
  double r = std::sqrt(r2);
  for (int it = 0; it < 5; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!use[i] || !(w[i] > 0)) continue;
      const double dx = pts[i].x() - start.x - cx, dy = pts[i].y() - start.y - cy;
      const double dist = std::hypot(dx, dy);
      if (dist <= 1e-9) continue;
      const Eigen::Vector3d J(-dx / dist, -dy / dist, -1.0);
      const double res = dist - r;
      JtJ += w[i] * J * J.transpose();
      Jtr += w[i] * J * res;
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return f;
    cx += step[0];
    cy += step[1];
    r += step[2];
    if (step.norm() < 1e-6) break;
  }
  f.x = start.x + cx;
  f.y = start.y + cy;
  f.r = r;
  f.ok = std::isfinite(f.x) && std::isfinite(f.y) && r > 0 && std::isfinite(r);
  return f;
}

Trim mad_trim(const double* dist, char* use, int n, double min_px, double max_px, double* scratch) {
  int m = 0;
  for (int k = 0; k < n; ++k)
    if (use[k]) scratch[m++] = dist[k];
  const double thr = std::clamp(3.5 * 1.4826 * median_high_in_place(std::span<double>(scratch, static_cast<std::size_t>(m))),
                                min_px, max_px);
  Trim t;
  double sum_sq = 0;
  for (int k = 0; k < n; ++k) {
    if (!use[k]) continue;
    if (dist[k] > thr) {
      use[k] = 0;
    } else {
      ++t.kept;
      sum_sq += dist[k] * dist[k];
    }
  }
  t.rms_px = t.kept > 0 ? std::sqrt(sum_sq / t.kept) : 0.0;
  return t;
}

namespace {

constexpr double kStep = 0.5;  // px between profile samples

struct Peak {
  double rho = 0;       // px from the ray origin
  double strength = 0;  // signed derivative at the edge (intensity / px), > 0
};

struct RayEdge {
  double rho = 0;       // px from the ray origin
  double strength = 0;  // signed derivative at the edge (intensity / px), > 0
  bool found = false;
  bool inside = false;  // whole window inside the image
  // collect: the edges at least half as strong as the strongest, outer to
  // inner (at most kMaxPeaks; a fixed array: no allocation per ray)
  static constexpr int kMaxPeaks = 32;
  std::array<Peak, kMaxPeaks> peaks{};
  int n_peaks = 0;
};

// `need`: the ray counts as inside the image if its samples reach at least this
// far (px); beyond the image border the window is cut short. The edge is the
// outermost peak; with `collect`, all peaks are kept in `peaks` (the caller
// may pick another).
RayEdge ray_edge(const cv::Mat& f, double cx, double cy, double c, double s, double lo, double hi, double need,
                 int sign, bool collect = false) {
  RayEdge e;
  int n = static_cast<int>(std::ceil((hi - lo) / kStep)) + 5;  // 2 extra samples each side
  thread_local std::vector<float> prof_buf, d_buf;  // reused: no allocation per ray
  prof_buf.resize(n);
  d_buf.assign(n, 0.0f);
  float* prof = prof_buf.data();
  for (int i = 0; i < n; ++i) {
    const double rho = lo + (i - 2) * kStep;
    if (!sample(f, cx + rho * c, cy + rho * s, prof[i])) {
      if (rho - 2 * kStep < need) return e;  // too short to hold the edge
      n = i;
      break;
    }
  }
  if (n < 7) return e;
  e.inside = true;
  float* d = d_buf.data();
  for (int i = 1; i + 1 < n; ++i) d[i] = sign * (prof[i + 1] - prof[i - 1]) / static_cast<float>(2 * kStep);
  // Candidate edges: local maxima at least half as strong as the strongest.
  // The outer edge is by default the outermost of them (a front-lit
  // highlight's edge can be the strongest, but it lies inside the outline).
  float strongest = 0;
  for (int i = 2; i + 2 < n; ++i)
    if (d[i] > 0 && d[i] >= d[i - 1] && d[i] > d[i + 1]) strongest = std::max(strongest, d[i]);
  if (!(strongest > 0)) return e;
  for (int i = n - 3; i >= 2; --i) {
    if (!(d[i] >= 0.5f * strongest && d[i] >= d[i - 1] && d[i] > d[i + 1])) continue;
    // Sub-sample position: centroid of the derivative peak (samples above half
    // its height, within +-1 px). Unlike a 3-point parabola it is not pulled
    // toward the sample grid when the peak is flat-topped (sharp, aliased edges).
    const float b = d[i];
    double sw = 0, sr = 0;
    for (int j = std::max(1, i - 2); j <= std::min(n - 2, i + 2); ++j) {
      if (d[j] < 0.5f * b) {
        if (j < i) { sw = sr = 0; continue; }  // keep only the run connected to the peak
        break;
      }
      sw += d[j];
      sr += d[j] * j;
    }
    const double rho = lo + (sr / sw - 2) * kStep;
    if (!e.found) {  // the outermost
      e.rho = rho;
      e.strength = b;
      e.found = true;
    }
    if (!collect) break;
    e.peaks[e.n_peaks++] = {rho, b};
    if (e.n_peaks == RayEdge::kMaxPeaks) break;
  }
  return e;
}

// The radius most rays agree on: a strength-weighted histogram (bins of
// `bin` px, each peak spread over its bin and the two beside it) of all rays'
// candidate edges. A neighbour's edges lie at different distances on
// different rays, the disk's own outline at the same one on all.
double consensus_radius(const std::vector<RayEdge>& rays, double lo, double hi, double bin) {
  const int nb = static_cast<int>(std::ceil((hi - lo) / bin)) + 1;
  if (nb < 1) return -1;
  std::vector<double> h(nb, 0.0);
  for (const auto& r : rays)
    for (int q = 0; q < r.n_peaks; ++q) {
      const Peak& pk = r.peaks[q];
      const int k = static_cast<int>(std::floor((pk.rho - lo) / bin));
      for (int j = k - 1; j <= k + 1; ++j)
        if (j >= 0 && j < nb) h[j] += (j == k ? 1.0 : 0.5) * pk.strength;
    }
  const int best = static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
  return h[best] > 0 ? lo + (best + 0.5) * bin : -1;
}

// Wide window: a ray may cross several edges of our sign (a neighbour's far
// side, a ring's second edge); take on each the one nearest the radius most
// rays agree on.
void take_consensus_edges(std::vector<RayEdge>& rays, double lo, double hi, double bin) {
  const double r_star = consensus_radius(rays, lo, hi, bin);
  if (!(r_star > 0)) return;
  for (auto& ray : rays) {
    if (!ray.found) continue;
    const Peak* pick = &ray.peaks[0];
    for (int q = 1; q < ray.n_peaks; ++q)
      if (std::abs(ray.peaks[q].rho - r_star) < std::abs(pick->rho - r_star)) pick = &ray.peaks[q];
    ray.rho = pick->rho;
    ray.strength = pick->strength;
  }
}

// The rays of one disk's outline fit: their directions and, each round, the
// edge point each ray found, its strength, its fit weight and whether the fit
// uses it.
struct OutlineRays {
  explicit OutlineRays(int n) : cs(n), sn(n), pts(n), w(n), strength(n), use(n) {
    for (int k = 0; k < n; ++k) {
      cs[k] = std::cos(2 * units::pi * k / n);
      sn[k] = std::sin(2 * units::pi * k / n);
    }
  }
  std::vector<double> cs, sn;
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> w, strength;
  std::vector<char> use;
};

// Each ray's edge in [lo, hi] px from the centre of `from` (the window needed
// reaches 2 tolerances past its radius); `wide` (the first round): the
// candidates collected, the one nearest the consensus radius taken.
const std::vector<RayEdge>& cast_rays(const cv::Mat& smooth, const CircleFit& from, const OutlineRays& o, double lo,
                                      double hi, double scale, int edge_sign, bool wide) {
  thread_local std::vector<RayEdge> rays;  // reused: no allocation per disk
  const int n = static_cast<int>(o.cs.size());
  rays.resize(n);
  for (int k = 0; k < n; ++k)
    rays[k] = ray_edge(smooth, from.x, from.y, o.cs[k], o.sn[k], lo, hi, std::min(hi, from.r + 2 * scale), edge_sign, wide);
  if (wide) take_consensus_edges(rays, lo, hi, scale);
  return rays;
}

// The rays' edges as outline points (from the centre of `from`) into `o`.
// Weak edges are not the outline: rays into a contact or a narrow gap see an
// edge squeezed (and shifted inward) by the neighbour's edge; they are not
// used, and weights strength^2 favour rays that cross into open background.
// Returns the typical strength (upper quartile of the edges found), or none
// when fewer than half the rays lie inside the image or fewer than 6 found an
// edge. `n_inside`: the rays inside the image.
std::optional<double> take_edge_points(const std::vector<RayEdge>& edges, const CircleFit& from, double min_strength_frac,
                                       OutlineRays& o, int& n_inside) {
  const int n = static_cast<int>(edges.size());
  n_inside = 0;
  std::vector<double> found_strengths;
  for (int k = 0; k < n; ++k) {
    const RayEdge& e = edges[k];
    n_inside += e.inside;
    o.use[k] = e.found;
    o.strength[k] = e.found ? e.strength : 0;
    if (e.found) {
      o.pts[k] = {from.x + e.rho * o.cs[k], from.y + e.rho * o.sn[k]};
      found_strengths.push_back(e.strength);
    }
  }
  if (n_inside < n / 2 || found_strengths.size() < 6) return std::nullopt;
  std::sort(found_strengths.begin(), found_strengths.end());
  const double typical = found_strengths[found_strengths.size() * 3 / 4];
  for (int k = 0; k < n; ++k) {
    if (o.use[k] && o.strength[k] < min_strength_frac * typical) o.use[k] = 0;
    o.w[k] = o.strength[k] * o.strength[k];
  }
  return typical;
}

// The circle through the points in use, fitted again after each of three
// trims of the rays far from it (neighbours, highlights); ok = false when a
// fit fails or fewer than 6 rays are kept. `rms`: the last trim's, px.
CircleFit fit_trimmed(OutlineRays& o, const CircleFit& start, double scale, double outlier_px, double& rms) {
  const int n = static_cast<int>(o.use.size());
  CircleFit f = fit_circle(o.pts, o.w, o.use, start);
  if (!f.ok) return f;
  std::vector<double> dist(n), scratch(n);
  for (int trim = 0; trim < 3; ++trim) {
    for (int k = 0; k < n; ++k)
      if (o.use[k]) dist[k] = std::abs(std::hypot(o.pts[k].x() - f.x, o.pts[k].y() - f.y) - f.r);
    const Trim t = mad_trim(dist.data(), o.use.data(), n, 0.3 * scale, outlier_px, scratch.data());
    rms = t.rms_px;
    if (t.kept < 6) {
      f.ok = false;
      return f;
    }
    const CircleFit g = fit_circle(o.pts, o.w, o.use, f);
    if (!g.ok) return g;
    f = g;
  }
  return f;
}

// The fitted circle as a detection. Quality: the fraction of rays (inside the
// image) with a consistent edge (not weak, on the fitted circle), times a
// penalty for the fit residual (`rel_rms`: rms / scale, px at r ~ 12).
Candidate outline_candidate(const OutlineRays& o, const CircleFit& f, double typical, double outlier_px, double rel_rms,
                            int n_inside) {
  std::vector<double> in_strengths;
  int consistent = 0;
  for (std::size_t k = 0; k < o.use.size(); ++k) {
    if (o.use[k]) in_strengths.push_back(o.strength[k]);
    if (o.strength[k] >= 0.3 * typical &&
        std::abs(std::hypot(o.pts[k].x() - f.x, o.pts[k].y() - f.y) - f.r) <= outlier_px)
      ++consistent;
  }
  Candidate c;
  c.x = f.x;
  c.y = f.y;
  c.r = f.r;
  c.contrast = median_high(std::move(in_strengths));  // the rays in use: >= 6
  c.quality = (static_cast<double>(consistent) / n_inside) / (1.0 + rel_rms * rel_rms);
  c.ok = true;
  return c;
}

}  // namespace

Candidate refine_outline(const cv::Mat& smooth, const Candidate& seed, int edge_sign, const DetectParams& p) {
  const double rho_a = (1 - p.edge_search_frac) * p.r_min_px, rho_b = (1 + p.edge_search_frac) * p.r_max_px;
  OutlineRays rays(p.n_rays);
  CircleFit cur{seed.x, seed.y, seed.r, true};
  Candidate out = seed;
  out.ok = false;
  // Tolerances (px) are set for the paper's r ~ 12 px and grow with larger
  // disks, whose real outlines are rougher in absolute terms.
  const double scale = std::max(1.0, seed.r / 12.0);
  const double half_windows[3] = {0, 2.5 * scale, 1.5 * scale};  // 0: the full search range
  const double outlier_px = p.edge_outlier_px * scale;
  // Rounds 2 and 3 re-cast the rays from the fitted centre, narrower.
  for (int round = 0; round < 3; ++round) {
    const double lo = round == 0 ? rho_a : std::max(rho_a, cur.r - half_windows[round]);
    const double hi = round == 0 ? rho_b : std::min(rho_b, cur.r + half_windows[round]);
    if (!(hi > lo + 1.0)) return out;
    const auto& edges = cast_rays(smooth, cur, rays, lo, hi, scale, edge_sign, round == 0);
    int n_inside = 0;
    const std::optional<double> typical = take_edge_points(edges, cur, p.edge_min_strength_frac, rays, n_inside);
    if (!typical) return out;
    double rms = 0;
    const CircleFit f = fit_trimmed(rays, cur, scale, outlier_px, rms);
    if (!f.ok) return out;
    // The centre may not wander off the seed's disk, and the radius stays in range.
    if (std::hypot(f.x - seed.x, f.y - seed.y) > seed.r || f.r < rho_a || f.r > rho_b) return out;
    cur = f;
    out = outline_candidate(rays, f, *typical, outlier_px, rms / scale, n_inside);
  }
  return out;
}

Candidate refine_centroid(const cv::Mat& weights, const Candidate& seed) {
  Candidate c = seed;
  for (int it = 0; it < 10; ++it) {
    const double rw = c.r + 1.0;
    const int i0 = std::max(0, static_cast<int>(std::floor(c.y - rw - 1))),
              i1 = std::min(weights.rows - 1, static_cast<int>(std::ceil(c.y + rw + 1)));
    const int j0 = std::max(0, static_cast<int>(std::floor(c.x - rw - 1))),
              j1 = std::min(weights.cols - 1, static_cast<int>(std::ceil(c.x + rw + 1)));
    double sw = 0, sx = 0, sy = 0;
    for (int i = i0; i <= i1; ++i) {
      const float* row = weights.ptr<float>(i);
      for (int j = j0; j <= j1; ++j) {
        // Soft window edge: pixels straddling the window count partially.
        const double win = std::clamp(rw + 0.5 - std::hypot(j - c.x, i - c.y), 0.0, 1.0);
        const double v = win * row[j];
        sw += v;
        sx += v * j;
        sy += v * i;
      }
    }
    if (!(sw > 0)) return c;
    const double nx = sx / sw, ny = sy / sw;
    const double shift = std::hypot(nx - c.x, ny - c.y);
    c.x = nx;
    c.y = ny;
    if (shift < 1e-3) break;
  }
  return c;
}

}  // namespace ptv::imaging::detail
