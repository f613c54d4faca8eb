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

// One pass over a particle's edge band at centre (x, y): calls
// f(dx, dy, rho, own, shared) for each band pixel with a finite value,
// own the pixel minus the background and the neighbours' templates (at their
// places in `at`), shared the sum of those templates' magnitudes.
template <class At, class F>
void for_band(const cv::Mat& image, const Appearance& a, const EdgeBand& band, const std::vector<int>& neighbours,
              At&& at, double x, double y, F&& f) {
  const double rmax = a.rmax(), rmax2 = rmax * rmax;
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
    const int j0 = std::max(0, static_cast<int>(std::ceil(x - outer))),
              j1 = std::min(image.cols - 1, static_cast<int>(std::floor(x + outer)));
    const float* row = image.ptr<float>(i);
    for (int j = j0; j <= j1; ++j) {
      const double dx = j - x;
      if (inner > 0 && std::abs(dx) < inner) {
        j = static_cast<int>(std::floor(x + inner));  // over the core: the loop's ++j lands past it
        continue;
      }
      const double v = row[j];
      if (!std::isfinite(v)) continue;  // clipped pixel
      double own = v - a.background, shared = 0;
      for (int e = 0; e < n_reach; ++e) {
        const RowReach& n = reach[static_cast<std::size_t>(e)];
        if (j <= n.lo || j >= n.hi) continue;
        const double d2 = (j - n.x) * (j - n.x) + n.dy2;
        if (d2 >= rmax2) continue;
        const double o = n.g * radial_profile(a, std::sqrt(d2));
        own -= o;
        shared += std::abs(o);
      }
      f(dx, dy, std::sqrt(dx * dx + dy2), own, shared);
    }
  }
}

}  // namespace

void fit_edge_band(const cv::Mat& image, const Appearance& a, const EdgeBand& band, std::vector<ModelParticle>& ps,
                   const FitSchedule& f, ThreadPool* pool) {
  if (ps.empty() || band.empty()) return;
  const double rmax = a.rmax();
  const std::vector<std::vector<int>> neighbours = neighbour_lists(ps, rmax + band.rho_hi + 2.0);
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
      for (std::size_t k = b * kParticlesPerBlock; k < std::min(ps.size(), (b + 1) * kParticlesPerBlock); ++k) {
        ModelParticle p = last[k];
        if (p.fixed || !active[k]) continue;
        double total = 0;
        for (int step = 0; step < f.steps; ++step) {
          double sxx = 0, sxy = 0, sxv = 0, syy = 0, syv = 0, svv = 0, rx = 0, ry = 0, rv = 0;
          for_band(image, a, band, neighbours[k], at, p.x, p.y,
                   [&](double dx, double dy, double rho, double own, double shared) {
                     if (shared > shared_max) return;
                     double slope;
                     const double t = radial_profile(a, rho, &slope);
                     const double r = own - p.g * t, w = tukey_weight(r, c);
                     if (w <= 0 || !(rho > 1e-9)) return;
                     const double jx = -p.g * slope * dx / rho, jy = -p.g * slope * dy / rho;
                     sxx += w * jx * jx, sxy += w * jx * jy, sxv += w * jx * t;
                     syy += w * jy * jy, syv += w * jy * t, svv += w * t * t;
                     rx += w * jx * r, ry += w * jy * r, rv += w * t * r;
                   });
          Eigen::Matrix3d N;
          N << sxx * (1 + 1e-3), sxy, sxv, sxy, syy * (1 + 1e-3), syv, sxv, syv, svv * (1 + 1e-3);
          Eigen::Vector3d delta = N.ldlt().solve(Eigen::Vector3d(rx, ry, rv));
          if (!delta.allFinite()) break;
          const double len = std::hypot(delta[0], delta[1]);
          if (len > f.max_step_px) delta *= f.max_step_px / len;
          p.x += delta[0];
          p.y += delta[1];
          p.g = std::clamp(p.g + delta[2], 0.05, 20.0);
          total += std::min(len, f.max_step_px);
          if (len < 1e-3) break;
        }
        moved[k] = total;
        ps[k] = p;
      }
    });
  }
  // Quality: normalised cross-correlation of the band's own values with the template's.
  run_items(pool, n_blocks, [&](std::size_t b) {
    const auto at = [&](int q) -> const ModelParticle& { return ps[static_cast<std::size_t>(q)]; };
    for (std::size_t k = b * kParticlesPerBlock; k < std::min(ps.size(), (b + 1) * kParticlesPerBlock); ++k) {
      ModelParticle& p = ps[k];
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      int n = 0;
      for_band(image, a, band, neighbours[k], at, p.x, p.y, [&](double, double, double rho, double own, double) {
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
