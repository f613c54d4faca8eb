// The learned radial appearance fitted on its edge band (see model.hpp,
// fit_edge_band): the guided frames' refinement of the model method, at a
// cost per particle near the outline's rays instead of every pixel of the
// particle's window.
//
// Why the edge band suffices: a radial template's value changes with the
// centre only where its profile has a slope, so the pixels of the flat core
// and of the empty tail say nothing about where the particle is. The band's
// pixels are read at their centres, as the full fit reads them: sampling
// along rays by bilinear interpolation was tried first and blurs a sharp edge
// (0.033 px rms on rendered sharp disks where the full fit gives 0.006 px).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "guided.hpp"
#include "model.hpp"

namespace ptv::imaging::detail {

namespace {

// Particles whose templates can reach a sample of particle k: centres closer
// than rmax + the outermost sample + a margin for the motion during the fit.
std::vector<std::vector<int>> neighbour_lists(const std::vector<ModelParticle>& ps, double reach) {
  std::vector<std::vector<int>> out(ps.size());
  if (ps.empty()) return out;
  double x0 = ps[0].x, y0 = ps[0].y, x1 = x0, y1 = y0;
  for (const auto& p : ps) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const int nx = static_cast<int>((x1 - x0) / reach) + 1, ny = static_cast<int>((y1 - y0) / reach) + 1;
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  const auto cell_of = [&](const ModelParticle& p, int& cx, int& cy) {
    cx = std::clamp(static_cast<int>((p.x - x0) / reach), 0, nx - 1);
    cy = std::clamp(static_cast<int>((p.y - y0) / reach), 0, ny - 1);
  };
  for (std::size_t k = 0; k < ps.size(); ++k) {
    int cx, cy;
    cell_of(ps[k], cx, cy);
    cells[static_cast<std::size_t>(cy) * nx + cx].push_back(static_cast<int>(k));
  }
  const double reach2 = reach * reach;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    int cx, cy;
    cell_of(ps[k], cx, cy);
    for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x)
        for (int q : cells[static_cast<std::size_t>(y) * nx + x]) {
          if (q == static_cast<int>(k)) continue;
          const double dx = ps[static_cast<std::size_t>(q)].x - ps[k].x, dy = ps[static_cast<std::size_t>(q)].y - ps[k].y;
          if (dx * dx + dy * dy < reach2) out[k].push_back(q);
        }
  }
  return out;
}

constexpr std::size_t kParticlesPerBlock = 64;
  // work items of a sweep: small enough to balance 2 threads

}  // namespace

EdgeBand edge_band(const Appearance& a) {
  EdgeBand band;
  if (a.empty() || !a.grids.empty()) return band;
  // Where the profile's slope is at least 5 % of its steepest, widened by half
  // a pixel (the centre moves during the fit).
  const int nk = a.n_knots;
  double steepest = 0;
  for (int i = 0; i + 1 < nk; ++i)
    steepest = std::max(steepest, std::abs(a.coef[static_cast<std::size_t>(i + 1)] - a.coef[static_cast<std::size_t>(i)]));
  if (!(steepest > 0)) return band;
  int lo = -1, hi = -1;
  for (int i = 0; i + 1 < nk; ++i)
    if (std::abs(a.coef[static_cast<std::size_t>(i + 1)] - a.coef[static_cast<std::size_t>(i)]) >= 0.05 * steepest) {
      if (lo < 0) lo = i;
      hi = i + 1;
    }
  band.rho_lo = std::max(0.0, lo * a.h - 0.5);
  band.rho_hi = std::min(a.rmax() - a.h, hi * a.h + 0.5);
  return band;
}

namespace {

// A neighbour whose template reaches the current image row: its centre, its
// squared distance to the row, its gain and the columns it reaches.
struct RowReach {
  double x, dy2, g, lo, hi;
};

// The columns of image row i that the band at centre x covers: [j0, j1]
// without the core (|j - x| < inner), as one or two runs.
struct BandRuns {
  int n = 0;
  std::array<std::array<int, 2>, 2> run{};
};

BandRuns band_runs(double x, double outer, double inner, int cols) {
  BandRuns r;
  const int j0 = std::max(0, static_cast<int>(std::ceil(x - outer))),
            j1 = std::min(cols - 1, static_cast<int>(std::floor(x + outer)));
  if (j0 > j1) return r;
  // The first column past the core's left edge: if it is in the core, the
  // row is split there and resumes past the core's right edge.
  const int c = std::max(j0, static_cast<int>(std::floor(x - inner)) + 1);
  if (inner > 0 && c <= j1 && std::abs(c - x) < inner) {
    if (c > j0) r.run[static_cast<std::size_t>(r.n++)] = {j0, c - 1};
    const int resume = static_cast<int>(std::floor(x + inner)) + 1;
    if (resume <= j1) r.run[static_cast<std::size_t>(r.n++)] = {resume, j1};
  } else {
    r.run[static_cast<std::size_t>(r.n++)] = {j0, j1};
  }
  return r;
}

// One pass over a particle's edge band at centre (x, y): calls
// f(dx, dy, rho, own, shared) for each band pixel with a finite value, in
// reading order, own the pixel minus the background and the neighbours'
// templates (at their places in `at`), shared the sum of those templates'
// magnitudes. Row by row: the pixels of a run first, then each neighbour
// that reaches the row subtracted over the columns it reaches (in the
// neighbours' order, so each pixel's sum is the same as pixel by pixel).
// for_band's scratch: one run's own and shared values.
struct RowScratch {
  std::vector<double> own, shared;
};

template <class At, class F>
void for_band(const cv::Mat& image, const Appearance& a, const EdgeBand& band, const std::vector<int>& neighbours,
              At&& at, double x, double y, RowScratch& rows, F&& f) {
  const double rmax = a.rmax(), rmax2 = rmax * rmax;
  const RadialLookup profile(a);
  std::vector<double>& own_row = rows.own;
  std::vector<double>& shared_row = rows.shared;
  const double lo2 = band.rho_lo * band.rho_lo, hi2 = band.rho_hi * band.rho_hi;
  const int i0 = std::max(0, static_cast<int>(std::ceil(y - band.rho_hi))),
            i1 = std::min(image.rows - 1, static_cast<int>(std::floor(y + band.rho_hi)));
  std::array<RowReach, 12> reach;
  for (int i = i0; i <= i1; ++i) {
    const double dy = i - y, dy2 = dy * dy;
    if (dy2 > hi2) continue;
    int n_reach = 0;
    for (int q : neighbours) {
      const ModelParticle& n = at(q);
      const double ndy = i - n.y, ndy2 = ndy * ndy;
      if (ndy2 >= rmax2 || n_reach == static_cast<int>(reach.size())) continue;
      const double w = std::sqrt(rmax2 - ndy2);
      reach[static_cast<std::size_t>(n_reach++)] = {n.x, ndy2, n.g, n.x - w, n.x + w};
    }
    const double outer = std::sqrt(hi2 - dy2), inner = dy2 < lo2 ? std::sqrt(lo2 - dy2) : -1.0;
    const BandRuns runs = band_runs(x, outer, inner, image.cols);
    const float* row = image.ptr<float>(i);
    for (int r = 0; r < runs.n; ++r) {
      const int ja = runs.run[static_cast<std::size_t>(r)][0], jb = runs.run[static_cast<std::size_t>(r)][1];
      const auto len = static_cast<std::size_t>(jb - ja + 1);
      own_row.resize(len);
      shared_row.assign(len, 0.0);
      for (int j = ja; j <= jb; ++j) own_row[static_cast<std::size_t>(j - ja)] = row[j] - a.background;
      for (int e = 0; e < n_reach; ++e) {
        const RowReach& n = reach[static_cast<std::size_t>(e)];
        // The columns strictly inside (lo, hi).
        const int ka = std::max(ja, static_cast<int>(std::floor(n.lo)) + 1),
                  kb = std::min(jb, static_cast<int>(std::ceil(n.hi)) - 1);
        for (int j = ka; j <= kb; ++j) {
          const double d2 = (j - n.x) * (j - n.x) + n.dy2;
          if (d2 >= rmax2) continue;
          double slope;
          const double o = n.g * profile.value(std::sqrt(d2), slope);
          own_row[static_cast<std::size_t>(j - ja)] -= o;
          shared_row[static_cast<std::size_t>(j - ja)] += std::abs(o);
        }
      }
      for (int j = ja; j <= jb; ++j) {
        const double own = own_row[static_cast<std::size_t>(j - ja)];
        if (!std::isfinite(own)) continue;  // clipped pixel
        const double dx = j - x;
        f(dx, dy, std::sqrt(dx * dx + dy2), own, shared_row[static_cast<std::size_t>(j - ja)]);
      }
    }
  }
}

// One step's band pixels, gathered before the sums so that the loop over
// them has no branch on the neighbours and keeps its sums in registers.
struct BandSamples {
  std::vector<double> dx, dy, rho, own;
  RowScratch rows;  // for_band's
  void clear() { dx.clear(), dy.clear(), rho.clear(), own.clear(); }
  void add(double x, double y, double r, double o) { dx.push_back(x), dy.push_back(y), rho.push_back(r), own.push_back(o); }
};

struct NormalSums {
  double sxx = 0, sxy = 0, sxv = 0, syy = 0, syv = 0, svv = 0, rx = 0, ry = 0, rv = 0;
};

// The Gauss-Newton normal equations' sums over the samples, Tukey-weighted at
// scale c, for a particle of gain g.
NormalSums normal_sums(const BandSamples& b, const Appearance& a, double g, double c) {
  const std::size_t n = b.dx.size();
  const double* dxs = b.dx.data();
  const double* dys = b.dy.data();
  const double* rhos = b.rho.data();
  const double* owns = b.own.data();
  const RadialLookup profile(a);
  const double inv_c = 1 / c;
  // Written without branches (selects), each sum in its own register.
  double sxx = 0, sxy = 0, sxv = 0, syy = 0, syv = 0, svv = 0, rx = 0, ry = 0, rv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = rhos[i], dx = dxs[i], dy = dys[i];
    double slope;
    const double value = profile.value(rho, slope);
    const bool off_centre = rho > 1e-9;  // at the centre the slope has no direction: template and slope taken as 0
    const double tv = off_centre ? value : 0.0;
    const double gs = off_centre ? -g * slope / rho : 0.0;  // d(g T)/d(rho) / rho, sign: the centre moves
    const double r = owns[i] - g * tv, u = r * inv_c, q = 1 - u * u;
    const double w = q > 0 ? q * q : 0.0;
    const double jx = gs * dx, jy = gs * dy;
    const double wjx = w * jx, wjy = w * jy, wt = w * tv;
    sxx += wjx * jx, sxy += wjx * jy, sxv += wjx * tv;
    syy += wjy * jy, syv += wjy * tv, svv += wt * tv;
    rx += wjx * r, ry += wjy * r, rv += wt * r;
  }
  return {sxx, sxy, sxv, syy, syv, svv, rx, ry, rv};
}

// One particle's damped Gauss-Newton steps on its edge band (`at`: the
// neighbours' places it sees), at most f.max_step_px a step; pixels the
// neighbours' templates reach by more than shared_max are left out. Returns
// how far it moved (px).
template <class At>
double fit_on_band(const cv::Mat& image, const Appearance& a, const EdgeBand& band, const std::vector<int>& neighbours,
                   At&& at, double c, double shared_max, const FitSchedule& f, BandSamples& samples, ModelParticle& p) {
  double total = 0;
  for (int step = 0; step < f.steps; ++step) {
    samples.clear();
    for_band(image, a, band, neighbours, at, p.x, p.y, samples.rows,
             [&](double dx, double dy, double rho, double own, double shared) {
               if (shared <= shared_max) samples.add(dx, dy, rho, own);
             });
    const NormalSums m = normal_sums(samples, a, p.g, c);
    Eigen::Matrix3d N;
    N << m.sxx * (1 + 1e-3), m.sxy, m.sxv, m.sxy, m.syy * (1 + 1e-3), m.syv, m.sxv, m.syv, m.svv * (1 + 1e-3);
    Eigen::Vector3d delta = N.ldlt().solve(Eigen::Vector3d(m.rx, m.ry, m.rv));
    if (!delta.allFinite()) break;
    const double len = std::hypot(delta[0], delta[1]);
    if (len > f.max_step_px) delta *= f.max_step_px / len;
    p.x += delta[0];
    p.y += delta[1];
    p.g = std::clamp(p.g + delta[2], 0.05, 20.0);
    total += std::min(len, f.max_step_px);
    if (len < 1e-3) break;
  }
  return total;
}

// Each particle's quality: normalised cross-correlation of its band's own
// values (the neighbours at their fitted places taken out) with its template's.
void band_quality(const cv::Mat& image, const Appearance& a, const EdgeBand& band,
                  const std::vector<std::vector<int>>& neighbours, std::vector<ModelParticle>& ps, ThreadPool* pool) {
  const std::size_t n_blocks = (ps.size() + kParticlesPerBlock - 1) / kParticlesPerBlock;
  run_items(pool, n_blocks, [&](std::size_t b) {
    const auto at = [&](int q) -> const ModelParticle& { return ps[static_cast<std::size_t>(q)]; };
    RowScratch rows;
    for (std::size_t k = b * kParticlesPerBlock; k < std::min(ps.size(), (b + 1) * kParticlesPerBlock); ++k) {
      ModelParticle& p = ps[k];
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      int n = 0;
      for_band(image, a, band, neighbours[k], at, p.x, p.y, rows, [&](double, double, double rho, double own, double) {
        const double t = radial_profile(a, rho);
        sa += own, sb += t, saa += own * own, sbb += t * t, sab += own * t;
        ++n;
      });
      if (n < 8) {
        p.quality = 0;
        continue;
      }
      p.quality = ncc_from_sums(n, sa, sb, saa, sbb, sab);
    }
  });
}

}  // namespace

void fit_edge_band(const cv::Mat& image, const Appearance& a, const EdgeBand& band, std::vector<ModelParticle>& ps,
                   const FitSchedule& f, ThreadPool* pool) {
  if (ps.empty() || band.empty()) return;
  const std::vector<std::vector<int>> neighbours = neighbour_lists(ps, a.rmax() + band.rho_hi + 2.0);
  std::vector<double> moved(ps.size(), 1.0);
  std::vector<ModelParticle> last = ps;
  // A particle is fitted again while it still moves.
  std::vector<char> active(ps.size(), 1);
  const std::size_t n_blocks = (ps.size() + kParticlesPerBlock - 1) / kParticlesPerBlock;
  for (int sweep = 0; sweep < f.sweeps; ++sweep) {
    if (sweep > 0) {
      bool any = false;
      for (std::size_t k = 0; k < ps.size(); ++k) {
        active[k] = moved[k] >= f.converged_px;
        any = any || active[k];
      }
      if (!any) break;
    }
    const double c = (sweep == 0 ? f.first_robust_scale : f.robust_scale) * a.contrast;
    // Decoupled sweeps: the pixels a neighbour's template reaches are left out.
    const double shared_max =
        sweep < f.decoupled_sweeps ? f.decoupled_below * a.contrast : std::numeric_limits<double>::infinity();
    // Gauss-Seidel within a block (its particles see each other's new places),
    // Jacobi between blocks (the others' places of the last sweep), so the
    // result does not depend on which thread ran which block.
    last = ps;
    run_items(pool, n_blocks, [&](std::size_t b) {
      const auto at = [&](int q) -> const ModelParticle& {
        const auto u = static_cast<std::size_t>(q);
        return u / kParticlesPerBlock == b ? ps[u] : last[u];
      };
      BandSamples samples;
      for (std::size_t k = b * kParticlesPerBlock; k < std::min(ps.size(), (b + 1) * kParticlesPerBlock); ++k) {
        ModelParticle p = last[k];
        if (p.fixed || !active[k]) continue;
        moved[k] = fit_on_band(image, a, band, neighbours[k], at, c, shared_max, f, samples, p);
        ps[k] = p;
      }
    });
  }
  band_quality(image, a, band, neighbours, ps, pool);
}

cv::Mat model_image_half(const cv::Size& full, const Appearance& a, const std::vector<ModelParticle>& ps) {
  cv::Mat m(cv::Size(full.width / 2, full.height / 2), CV_32F, cv::Scalar(a.background));
  const double rmax = a.rmax();
  for (const auto& p : ps) {
    // Half-resolution pixel (I, J) averages full pixels 2I..2I+1: its centre is at 2J + 0.5, 2I + 0.5.
    const int i0 = std::max(0, static_cast<int>(std::ceil((p.y - rmax - 0.5) / 2))),
              i1 = std::min(m.rows - 1, static_cast<int>(std::floor((p.y + rmax - 0.5) / 2)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((p.x - rmax - 0.5) / 2))),
              j1 = std::min(m.cols - 1, static_cast<int>(std::floor((p.x + rmax - 0.5) / 2)));
    for (int i = i0; i <= i1; ++i) {
      float* row = m.ptr<float>(i);
      const double dy = 2 * i + 0.5 - p.y;
      for (int j = j0; j <= j1; ++j) {
        const double dx = 2 * j + 0.5 - p.x, rho = std::sqrt(dx * dx + dy * dy);
        if (rho < rmax) row[j] += static_cast<float>(p.g * radial_profile(a, rho));
      }
    }
  }
  return m;
}

}  // namespace ptv::imaging::detail
