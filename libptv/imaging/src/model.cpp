// The "model" refinement (see model.hpp): learning the particle's image from
// the footage, fitting it to every particle jointly, seeding from it.
#include "model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace ptv::imaging::detail {

namespace {

// Pixels of one particle's window: |(j, i) - (x, y)| < rmax, inside the image.
template <class F>
void for_window(const cv::Size& size, double x, double y, double rmax, F&& f) {
  const int i0 = std::max(0, static_cast<int>(std::ceil(y - rmax))),
            i1 = std::min(size.height - 1, static_cast<int>(std::floor(y + rmax)));
  const int j0 = std::max(0, static_cast<int>(std::ceil(x - rmax))),
            j1 = std::min(size.width - 1, static_cast<int>(std::floor(x + rmax)));
  const double r2 = rmax * rmax;
  for (int i = i0; i <= i1; ++i) {
    const double dy = i - y;
    for (int j = j0; j <= j1; ++j) {
      const double dx = j - x;
      if (dx * dx + dy * dy < r2) f(i, j, dx, dy);
    }
  }
}

// Bilinear tile weights at (x, y): up to four (tile index, weight) pairs.
// Tile centres sit on a regular grid; outside the outer centres the nearest
// tiles hold (no extrapolation).
int tile_weights(const Appearance& a, double x, double y, std::array<std::pair<int, double>, 4>& out) {
  if (a.tiles <= 1) {
    out[0] = {0, 1.0};
    return 1;
  }
  const int n = a.tiles;
  auto axis = [n](double v, double extent, int& lo, double& f) {
    const double t = std::clamp(v / extent * n - 0.5, 0.0, n - 1.0);
    lo = std::min(static_cast<int>(std::floor(t)), n - 2);
    f = t - lo;
  };
  int tx, ty;
  double fx, fy;
  axis(x, a.frame_w, tx, fx);
  axis(y, a.frame_h, ty, fy);
  out[0] = {ty * n + tx, (1 - fx) * (1 - fy)};
  out[1] = {ty * n + tx + 1, fx * (1 - fy)};
  out[2] = {(ty + 1) * n + tx, (1 - fx) * fy};
  out[3] = {(ty + 1) * n + tx + 1, fx * fy};
  return 4;
}

double tukey_weight(double r, double c) {
  const double u = r / c;
  return std::abs(u) < 1 ? (1 - u * u) * (1 - u * u) : 0.0;
}

// The radial part's characteristic radii from its profile K (knots every h).
void describe_profile(Appearance& a) {
  const int nk = a.n_knots;
  const double* k = a.coef.data();  // tile 0, coefficient 0
  // Centre value: mean of the knots inside 0.3 of the support (flat core).
  double centre = 0;
  int n = 0;
  for (int i = 0; i < nk && i * a.h < 0.3 * a.rmax(); ++i, ++n) centre += k[i];
  centre = n ? centre / n : k[0];
  double peak = 0;
  for (int i = 0; i < nk; ++i) peak = std::max(peak, std::abs(k[i]));
  a.contrast = peak;
  auto crossing = [&](double level) {  // outermost rho where |K| falls through level * |centre|
    for (int i = nk - 2; i >= 0; --i) {
      const double v0 = k[i] / centre, v1 = k[i + 1] / centre;
      if (v0 >= level && v1 < level) return (i + (v0 - level) / (v0 - v1)) * a.h;
    }
    return 0.0;
  };
  if (std::abs(centre) > 0) {
    a.radius_px = crossing(0.5);
    a.edge_width_px = crossing(0.1) - crossing(0.9);
  }
}

// One pixel covered by one particle: where it falls on the template.
struct Cover {
  int pixel;      // i * width + j
  int particle;
  int knot;       // lower knot
  float frac;     // position between knot and knot + 1
  float c1, s1;   // cos phi, sin phi (harmonics by recurrence)
};

}  // namespace

ParticleTemplate particle_template(const Appearance& a, double x, double y) {
  ParticleTemplate p;
  p.a = &a;
  if (!a.grids.empty()) {
    p.n_grids = tile_weights(a, x, y, p.grid_weights);
    return p;
  }
  const std::size_t per_tile = static_cast<std::size_t>(a.n_coef()) * a.n_knots;
  p.coef.assign(per_tile, 0.0);
  std::array<std::pair<int, double>, 4> w;
  const int n = tile_weights(a, x, y, w);
  for (int q = 0; q < n; ++q) {
    const double* src = a.coef.data() + static_cast<std::size_t>(w[q].first) * per_tile;
    for (std::size_t c = 0; c < per_tile; ++c) p.coef[c] += w[q].second * src[c];
    if (!a.gauge.empty()) {
      p.gauge[0] += w[q].second * a.gauge[static_cast<std::size_t>(w[q].first)][0];
      p.gauge[1] += w[q].second * a.gauge[static_cast<std::size_t>(w[q].first)][1];
    }
  }
  return p;
}

double ParticleTemplate::eval(double dx, double dy, double* gx, double* gy) const {
  const Appearance& A = *a;
  if (n_grids > 0) {
    // Rendered kind: bilinear in each tile's grid (value, d/dx, d/dy), blended.
    double v = 0, vx = 0, vy = 0;
    for (int q = 0; q < n_grids; ++q) {
      const cv::Mat& g = A.grids[static_cast<std::size_t>(grid_weights[q].first)];
      const double w = grid_weights[q].second;
      const double o = 0.5 * (g.cols - 1);
      const double fx = dx / A.grid_h + o, fy = dy / A.grid_h + o;
      if (!(fx >= 0 && fy >= 0 && fx < g.cols - 1 && fy < g.rows - 1)) continue;
      const int j = static_cast<int>(fx), i = static_cast<int>(fy);
      const float ax = static_cast<float>(fx - j), ay = static_cast<float>(fy - i);
      const cv::Vec3f* r0 = g.ptr<cv::Vec3f>(i);
      const cv::Vec3f* r1 = g.ptr<cv::Vec3f>(i + 1);
      const cv::Vec3f c = (1 - ay) * ((1 - ax) * r0[j] + ax * r0[j + 1]) + ay * ((1 - ax) * r1[j] + ax * r1[j + 1]);
      v += w * c[0];
      vx += w * c[1];
      vy += w * c[2];
    }
    if (gx) {
      *gx = vx;
      *gy = vy;
    }
    return v;
  }
  const double rho = std::sqrt(dx * dx + dy * dy);
  const double t = rho / A.h;
  const int nk = A.n_knots;
  if (t >= nk - 1) {
    if (gx) *gx = *gy = 0;
    return 0;
  }
  const int i = static_cast<int>(t);
  const double f = t - i;
  const double* k = coef.data();
  double v = k[i] + f * (k[i + 1] - k[i]);
  double dv_drho = (k[i + 1] - k[i]) / A.h;
  double dv_dphi = 0;
  if (A.harmonics > 0 && rho > 1e-9) {
    const double c1 = dx / rho, s1 = dy / rho;
    double cm = 1, sm = 0;
    for (int m = 1; m <= A.harmonics; ++m) {
      const double cn = cm * c1 - sm * s1, sn = sm * c1 + cm * s1;
      cm = cn;
      sm = sn;
      const double* ka = k + static_cast<std::size_t>(2 * m - 1) * nk;
      const double* kb = ka + nk;
      const double va = ka[i] + f * (ka[i + 1] - ka[i]), vb = kb[i] + f * (kb[i + 1] - kb[i]);
      v += va * cm + vb * sm;
      dv_drho += ((ka[i + 1] - ka[i]) * cm + (kb[i + 1] - kb[i]) * sm) / A.h;
      dv_dphi += m * (-va * sm + vb * cm);
    }
  }
  if (gx) {
    if (rho > 1e-9) {
      const double c1 = dx / rho, s1 = dy / rho;
      *gx = dv_drho * c1 - dv_dphi * s1 / rho;
      *gy = dv_drho * s1 + dv_dphi * c1 / rho;
    } else {
      *gx = *gy = 0;
    }
  }
  return v;
}

cv::Mat model_image(const cv::Size& size, const Appearance& a, const std::vector<ModelParticle>& particles) {
  cv::Mat m(size, CV_32F, cv::Scalar(a.background));
  const double rmax = a.rmax();
  for (const auto& p : particles) {
    const ParticleTemplate t = particle_template(a, p.x, p.y);
    for_window(size, p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
      m.at<float>(i, j) += static_cast<float>(p.g * t.eval(dx, dy));
    });
  }
  return m;
}

namespace {

// Least squares for one tile's profiles (n_coef x free knots) and, for the
// radial template, the background. `in_tile[k]`: particle k's template is an
// unknown here; the others are known (their current template) and subtracted.
void learn_tile(const cv::Mat& image, const std::vector<Cover>& covers, const std::vector<int>& cover_begin,
                const std::vector<Candidate>& particles, const std::vector<double>& gains, const std::vector<char>& in_tile,
                const std::vector<ParticleTemplate>& known, const std::vector<float>& weight, bool solve_background,
                Appearance& a, int tile) {
  const int nk = a.n_knots, nfree = nk - 1, nc = a.n_coef();
  const int nu = nc * nfree + (solve_background ? 1 : 0);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(nu, nu);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nu);
  const float* img = image.ptr<float>(0);
  std::vector<std::pair<int, double>> row;
  const int n_pixels = static_cast<int>(cover_begin.size()) - 1;
  for (int q = 0; q < n_pixels; ++q) {
    const int b0 = cover_begin[q], b1 = cover_begin[q + 1];
    if (b0 == b1) continue;
    bool any = false;
    for (int e = b0; e < b1; ++e) any |= in_tile[covers[e].particle] != 0;
    if (!any) continue;
    const int pix = covers[b0].pixel;
    const double w = weight.empty() ? 1.0 : weight[pix];
    if (w <= 0) continue;
    if (!std::isfinite(img[pix])) continue;  // clipped (saturated) pixels say nothing exact
    double y = img[pix] - (solve_background ? 0.0 : a.background);
    row.clear();
    for (int e = b0; e < b1; ++e) {
      const Cover& c = covers[e];
      const Candidate& p = particles[c.particle];
      if (!in_tile[c.particle]) {
        const int jj = pix % image.cols, ii = pix / image.cols;
        y -= gains[c.particle] * known[c.particle].eval(jj - p.x, ii - p.y);
        continue;
      }
      const double g = gains[c.particle];
      double cm = 1, sm = 0;
      for (int m = 0; m <= a.harmonics; ++m) {
        if (m > 0) {
          const double cn = cm * c.c1 - sm * c.s1, sn = sm * c.c1 + cm * c.s1;
          cm = cn;
          sm = sn;
        }
        for (int part = 0; part < (m == 0 ? 1 : 2); ++part) {
          const int coef_index = m == 0 ? 0 : 2 * m - 1 + part;
          const double basis = g * (m == 0 ? 1.0 : (part == 0 ? cm : sm));
          if (c.knot < nfree) row.emplace_back(coef_index * nfree + c.knot, basis * (1 - c.frac));
          if (c.knot + 1 < nfree) row.emplace_back(coef_index * nfree + c.knot + 1, basis * c.frac);
        }
      }
    }
    if (solve_background) row.emplace_back(nu - 1, 1.0);
    for (const auto& [u, v] : row) {
      rhs[u] += w * v * y;
      for (const auto& [u2, v2] : row) N(u, u2) += w * v * v2;
    }
  }
  // Regularisation: smooth profiles (second differences), harmonics vanish at
  // rho = 0 (the azimuth is undefined there), a small ridge for empty knots.
  const double scale = std::max(1e-12, N.diagonal().mean());
  for (int c = 0; c < nc; ++c) {
    const double lambda = (c == 0 ? 1e-4 : 1e-2) * scale;
    for (int i = 1; i + 1 < nfree; ++i) {
      const int u[3] = {c * nfree + i - 1, c * nfree + i, c * nfree + i + 1};
      const double d[3] = {1, -2, 1};
      for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s) N(u[r], u[s]) += lambda * d[r] * d[s];
    }
    if (c > 0) N(c * nfree, c * nfree) += 1e3 * scale;
    for (int i = 0; i < nfree; ++i) N(c * nfree + i, c * nfree + i) += 1e-6 * scale;
  }
  const Eigen::VectorXd sol = N.ldlt().solve(rhs);
  if (!sol.allFinite()) return;
  double* dst = a.coef.data() + static_cast<std::size_t>(tile) * nc * nk;
  for (int c = 0; c < nc; ++c) {
    for (int i = 0; i < nfree; ++i) dst[c * nk + i] = sol[c * nfree + i];
    dst[c * nk + nfree] = 0.0;
  }
  if (solve_background) a.background = sol[nu - 1];
}

// Covers of all particles, grouped by pixel (cover_begin: CSR offsets per
// pixel that has any; covers sorted by pixel).
void build_covers(const cv::Size& size, const std::vector<Candidate>& particles, const Appearance& a,
                  std::vector<Cover>& covers, std::vector<int>& begin) {
  covers.clear();
  const double rmax = a.rmax();
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const auto& p = particles[k];
    for_window(size, p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
      const double rho = std::sqrt(dx * dx + dy * dy);
      const double t = rho / a.h;
      Cover c;
      c.pixel = i * size.width + j;
      c.particle = static_cast<int>(k);
      c.knot = static_cast<int>(t);
      c.frac = static_cast<float>(t - c.knot);
      c.c1 = rho > 1e-9 ? static_cast<float>(dx / rho) : 1.0f;
      c.s1 = rho > 1e-9 ? static_cast<float>(dy / rho) : 0.0f;
      covers.push_back(c);
    });
  }
  std::stable_sort(covers.begin(), covers.end(), [](const Cover& x, const Cover& y) { return x.pixel < y.pixel; });
  begin.clear();
  for (std::size_t e = 0; e < covers.size(); ++e)
    if (e == 0 || covers[e].pixel != covers[e - 1].pixel) begin.push_back(static_cast<int>(e));
  begin.push_back(static_cast<int>(covers.size()));
}

// Tukey weights per pixel from the residual of the current model.
std::vector<float> robust_weights(const cv::Mat& image, const Appearance& a, const std::vector<Candidate>& particles,
                                  const std::vector<double>& gains) {
  std::vector<ModelParticle> mp;
  for (std::size_t k = 0; k < particles.size(); ++k) mp.push_back({particles[k].x, particles[k].y, gains[k]});
  const cv::Mat m = model_image(image.size(), a, mp);
  std::vector<float> w(image.total());
  const float* I = image.ptr<float>(0);
  const float* M = m.ptr<float>(0);
  const double c = 0.3 * a.contrast;
  for (std::size_t q = 0; q < w.size(); ++q) w[q] = static_cast<float>(tukey_weight(I[q] - M[q], c));
  return w;
}

}  // namespace

Appearance learn_appearance(const cv::Mat& image, const std::vector<Candidate>& seeds, const AppearanceOptions& o,
                            const std::vector<double>& seed_gains) {
  Appearance a;
  if (seeds.size() < 10 || image.empty()) return a;
  const double rmax = o.rmax_px > 0 ? o.rmax_px : o.radius_px + 3.0;
  a.h = 0.25;
  a.n_knots = static_cast<int>(std::ceil(rmax / a.h)) + 1;
  a.frame_w = image.cols;
  a.frame_h = image.rows;
  a.inner_px = o.inner_px;
  const std::vector<Candidate>& particles = seeds;
  const std::vector<double>& gains = seed_gains.empty() ? std::vector<double>(seeds.size(), 1.0) : seed_gains;
  std::vector<Cover> covers;
  std::vector<int> begin;
  build_covers(image.size(), particles, a, covers, begin);

  // 1. The radial template and the background, all particles at once.
  a.harmonics = 0;
  a.tiles = 1;
  a.coef.assign(static_cast<std::size_t>(a.n_knots), 0.0);
  std::vector<char> all(particles.size(), 1);
  std::vector<float> weight;
  for (int round = 0; round < o.learn_rounds; ++round) {
    learn_tile(image, covers, begin, particles, gains, all, {}, weight, true, a, 0);
    describe_profile(a);
    weight = robust_weights(image, a, particles, gains);
  }
  if (o.harmonics <= 0) return a;

  // 2. Harmonics per tile, the background fixed; particles outside the tile
  //    are modelled with the current templates.
  const Appearance radial = a;
  a.harmonics = o.harmonics;
  a.tiles = std::max(1, o.tiles);
  const std::size_t per_tile = static_cast<std::size_t>(a.n_coef()) * a.n_knots;
  a.coef.assign(per_tile * a.tiles * a.tiles, 0.0);
  for (int t = 0; t < a.tiles * a.tiles; ++t)
    std::copy(radial.coef.begin(), radial.coef.end(), a.coef.begin() + static_cast<std::ptrdiff_t>(t * per_tile));
  a.gauge.assign(static_cast<std::size_t>(a.tiles * a.tiles), {0.0, 0.0});
  std::vector<int> tile_of(particles.size());
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const int tx = std::clamp(static_cast<int>(particles[k].x / a.frame_w * a.tiles), 0, a.tiles - 1);
    const int ty = std::clamp(static_cast<int>(particles[k].y / a.frame_h * a.tiles), 0, a.tiles - 1);
    tile_of[k] = ty * a.tiles + tx;
  }
  for (int round = 0; round < 2; ++round) {
    std::vector<ParticleTemplate> known;
    known.reserve(particles.size());
    for (const auto& p : particles) known.push_back(particle_template(a, p.x, p.y));
    Appearance next = a;
    for (int t = 0; t < a.tiles * a.tiles; ++t) {
      std::vector<char> in_tile(particles.size());
      int count = 0;
      for (std::size_t k = 0; k < particles.size(); ++k) count += (in_tile[k] = tile_of[k] == t);
      if (count < 10) continue;  // too few: keep the radial template there
      learn_tile(image, covers, begin, particles, gains, in_tile, known, weight, false, next, t);
    }
    a = next;
    weight = robust_weights(image, a, particles, gains);
  }
  return a;
}

void fit_particles(const cv::Mat& image, const Appearance& a, std::vector<ModelParticle>& ps, int sweeps, int steps) {
  if (a.empty() || ps.empty()) return;
  cv::Mat model = model_image(image.size(), a, ps);
  const double rmax = a.rmax(), inner2 = a.inner_px * a.inner_px;
  const double c = 0.3 * a.contrast;
  const cv::Size size = image.size();
  std::vector<double> moved(ps.size(), 1.0);
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (std::size_t k = 0; k < ps.size(); ++k) {
      ModelParticle& p = ps[k];
      if (p.fixed || moved[k] < 1e-3) continue;  // converged particles stay
      double total_move = 0;
      for (int step = 0; step < steps; ++step) {
        const ParticleTemplate t = particle_template(a, p.x, p.y);
        Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
        Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
        for_window(size, p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
          if (dx * dx + dy * dy < inner2) return;
          double gx, gy;
          const double v = t.eval(dx, dy, &gx, &gy);
          const double r = image.at<float>(i, j) - model.at<float>(i, j);
          if (!std::isfinite(r)) return;  // clipped pixel
          const double w = tukey_weight(r, c);
          if (w <= 0) return;
          const Eigen::Vector3d J(-p.g * gx, -p.g * gy, v);
          JtJ += w * J * J.transpose();
          Jtr += w * J * r;
        });
        for (int d = 0; d < 3; ++d) JtJ(d, d) *= 1.0 + 1e-3;  // Levenberg damping
        Eigen::Vector3d delta = JtJ.ldlt().solve(Jtr);
        if (!delta.allFinite()) break;
        const double len = std::hypot(delta[0], delta[1]);
        if (len > 1.0) delta *= 1.0 / len;  // at most 1 px per step
        ModelParticle next = p;
        next.x += delta[0];
        next.y += delta[1];
        next.g = std::clamp(p.g + delta[2], 0.05, 20.0);
        // Replace this particle's contribution in the model image.
        for_window(size, p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
          model.at<float>(i, j) -= static_cast<float>(p.g * t.eval(dx, dy));
        });
        const ParticleTemplate tn = particle_template(a, next.x, next.y);
        for_window(size, next.x, next.y, rmax, [&](int i, int j, double dx, double dy) {
          model.at<float>(i, j) += static_cast<float>(next.g * tn.eval(dx, dy));
        });
        p = next;
        total_move += std::min(len, 1.0);
        if (len < 1e-3) break;
      }
      moved[k] = total_move;
    }
  }
  // Quality: normalised cross-correlation of the particle's window (image minus
  // the neighbours' model) with its own template.
  for (auto& p : ps) {
    const ParticleTemplate t = particle_template(a, p.x, p.y);
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int n = 0;
    for_window(size, p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
      const double v = t.eval(dx, dy);
      const double own = image.at<float>(i, j) - model.at<float>(i, j) + p.g * v;
      if (!std::isfinite(own)) return;
      sa += own;
      sb += v;
      saa += own * own;
      sbb += v * v;
      sab += own * v;
      ++n;
    });
    if (n < 4) {
      p.quality = 0;
      continue;
    }
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cab = sab - sa * sb / n;
    p.quality = va > 0 && vb > 0 ? cab / std::sqrt(va * vb) : 0.0;
  }
}

std::vector<Candidate> template_seeds(const cv::Mat& image, const Appearance& a, double threshold, double min_dist) {
  std::vector<Candidate> out;
  if (a.empty()) return out;
  // Normalised cross-correlation with the radial part over a circular window
  // (the disk and its edge): a square patch would reach into the neighbours'
  // disks in a dense packing and lower the score of every true centre.
  const double reach = std::min(a.rmax(), a.radius_px + 0.5 * a.edge_width_px + 1.0);
  const int half = std::max(2, static_cast<int>(std::ceil(reach)));
  if (image.rows <= 2 * half + 1 || image.cols <= 2 * half + 1) return out;
  Appearance a0 = a;
  a0.harmonics = 0;
  a0.tiles = 1;
  a0.gauge.clear();
  a0.coef.assign(a.coef.begin(), a.coef.begin() + a.n_knots);
  const ParticleTemplate radial = particle_template(a0, 0, 0);
  cv::Mat mask(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0)), tmpl = mask.clone();
  double n = 0, st = 0, stt = 0;
  for (int i = 0; i < mask.rows; ++i)
    for (int j = 0; j < mask.cols; ++j) {
      if (std::hypot(j - half, i - half) > reach) continue;
      const double v = radial.eval(j - half, i - half);
      mask.at<float>(i, j) = 1.0f;
      tmpl.at<float>(i, j) = static_cast<float>(v);
      n += 1;
      st += v;
      stt += v * v;
    }
  const double mean_t = st / n, var_t = stt - st * st / n;
  if (!(var_t > 0)) return out;
  // Zero-mean template inside the window: sum(T' I) needs no mean of I.
  for (int i = 0; i < mask.rows; ++i)
    for (int j = 0; j < mask.cols; ++j)
      if (mask.at<float>(i, j) > 0) tmpl.at<float>(i, j) -= static_cast<float>(mean_t);
  cv::Mat sti, si, sii, sq;
  cv::filter2D(image, sti, CV_32F, tmpl, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(image, si, CV_32F, mask, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::multiply(image, image, sq);
  cv::filter2D(sq, sii, CV_32F, mask, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat ncc(image.size(), CV_32F, cv::Scalar(0));
  for (int i = half; i < image.rows - half; ++i) {
    const float* a1 = sti.ptr<float>(i);
    const float* b1 = si.ptr<float>(i);
    const float* c1 = sii.ptr<float>(i);
    float* o = ncc.ptr<float>(i);
    for (int j = half; j < image.cols - half; ++j) {
      const double var_i = c1[j] - static_cast<double>(b1[j]) * b1[j] / n;
      o[j] = var_i > 1e-12 ? static_cast<float>(a1[j] / std::sqrt(var_i * var_t)) : 0.0f;
    }
  }
  const int q = std::max(1, static_cast<int>(std::floor(0.5 * min_dist)));
  cv::Mat peaks;
  cv::dilate(ncc, peaks, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * q + 1, 2 * q + 1)));
  struct Peak {
    double x, y, v;
  };
  std::vector<Peak> found;
  for (int i = 1; i + 1 < ncc.rows; ++i) {
    const float* row = ncc.ptr<float>(i);
    const float* pk = peaks.ptr<float>(i);
    for (int j = 1; j + 1 < ncc.cols; ++j) {
      const float v = row[j];
      if (v < threshold || v < pk[j]) continue;
      // Sub-pixel: a parabola through the peak along each axis.
      const double l = row[j - 1], r = row[j + 1], u = ncc.at<float>(i - 1, j), d = ncc.at<float>(i + 1, j);
      const double ox = std::clamp(0.5 * (l - r) / std::min(-1e-9, l - 2.0 * v + r), -0.5, 0.5);
      const double oy = std::clamp(0.5 * (u - d) / std::min(-1e-9, u - 2.0 * v + d), -0.5, 0.5);
      found.push_back({j + ox, i + oy, v});
    }
  }
  std::sort(found.begin(), found.end(), [](const Peak& x, const Peak& y) { return x.v > y.v; });
  for (const auto& pk : found) {
    const bool near = std::any_of(out.begin(), out.end(), [&](const Candidate& c) {
      return std::hypot(c.x - pk.x, c.y - pk.y) < min_dist;
    });
    if (near) continue;
    Candidate c;
    c.x = pk.x;
    c.y = pk.y;
    c.r = a.radius_px;
    c.quality = pk.v;
    c.ok = true;
    out.push_back(c);
  }
  return out;
}

}  // namespace ptv::imaging::detail
