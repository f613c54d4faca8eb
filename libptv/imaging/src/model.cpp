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

// One pixel covered by one particle: where it falls on the radial profile.
struct Cover {
  int pixel;      // i * width + j
  int particle;
  int knot;       // lower knot
  float frac;     // position between knot and knot + 1
};

}  // namespace

ParticleTemplate particle_template(const Appearance& a, double x, double y) {
  ParticleTemplate p;
  p.a = &a;
  if (!a.grids.empty()) p.n_grids = tile_weights(a, x, y, p.grid_weights);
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
  if (!gx) return radial_profile(A, rho);
  double d;  // dT/drho
  const double v = radial_profile(A, rho, &d);
  if (rho > 1e-9) {
    *gx = d * dx / rho;
    *gy = d * dy / rho;
  } else {
    *gx = *gy = 0;
  }
  return v;
}

void add_to_model(cv::Mat& model, const Appearance& a, const std::vector<ModelParticle>& particles) {
  const double rmax = a.rmax();
  for (const auto& p : particles) {
    const ParticleTemplate t = particle_template(a, p.x, p.y);
    for_window(model.size(), p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
      model.at<float>(i, j) += static_cast<float>(p.g * t.eval(dx, dy));
    });
  }
}

cv::Mat model_image(const cv::Size& size, const Appearance& a, const std::vector<ModelParticle>& particles) {
  cv::Mat m(size, CV_32F, cv::Scalar(a.background));
  add_to_model(m, a, particles);
  return m;
}

namespace {

// Least squares for the radial profile (free knots: all but the last, which
// is 0) and the background, given the centres and gains. `weight`: per pixel
// (robust weights of an earlier round), empty: all 1.
void solve_profile(const cv::Mat& image, const std::vector<Cover>& covers, const std::vector<int>& cover_begin,
                   const std::vector<double>& gains, const std::vector<float>& weight, Appearance& a) {
  const int nfree = a.n_knots - 1, nu = nfree + 1;  // knots, then the background
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(nu, nu);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nu);
  const float* img = image.ptr<float>(0);
  std::vector<std::pair<int, double>> row;
  const int n_pixels = static_cast<int>(cover_begin.size()) - 1;
  for (int q = 0; q < n_pixels; ++q) {
    const int b0 = cover_begin[q], b1 = cover_begin[q + 1];
    const int pix = covers[b0].pixel;
    const double w = weight.empty() ? 1.0 : weight[pix];
    if (!(w > 0) || !std::isfinite(img[pix])) continue;  // clipped (saturated) pixels say nothing exact
    row.clear();
    for (int e = b0; e < b1; ++e) {
      const Cover& c = covers[e];
      const double g = gains[c.particle];
      if (c.knot < nfree) row.emplace_back(c.knot, g * (1 - c.frac));
      if (c.knot + 1 < nfree) row.emplace_back(c.knot + 1, g * c.frac);
    }
    row.emplace_back(nu - 1, 1.0);
    for (const auto& [u, v] : row) {
      rhs[u] += w * v * img[pix];
      for (const auto& [u2, v2] : row) N(u, u2) += w * v * v2;
    }
  }
  // A smooth profile (second differences) and a small ridge for knots no pixel reached.
  const double scale = std::max(1e-12, N.diagonal().mean());
  for (int i = 1; i + 1 < nfree; ++i) {
    const int u[3] = {i - 1, i, i + 1};
    const double d[3] = {1, -2, 1};
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) N(u[r], u[s]) += 1e-4 * scale * d[r] * d[s];
  }
  for (int i = 0; i < nfree; ++i) N(i, i) += 1e-6 * scale;
  const Eigen::VectorXd sol = N.ldlt().solve(rhs);
  if (!sol.allFinite()) return;
  for (int i = 0; i < nfree; ++i) a.coef[static_cast<std::size_t>(i)] = sol[i];
  a.coef[static_cast<std::size_t>(nfree)] = 0.0;
  a.background = sol[nu - 1];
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
  a.coef.assign(static_cast<std::size_t>(a.n_knots), 0.0);
  const std::vector<double> gains = seed_gains.empty() ? std::vector<double>(seeds.size(), 1.0) : seed_gains;
  std::vector<Cover> covers;
  std::vector<int> begin;
  build_covers(image.size(), seeds, a, covers, begin);
  std::vector<float> weight;
  for (int round = 0; round < o.learn_rounds; ++round) {
    solve_profile(image, covers, begin, gains, weight, a);
    describe_profile(a);
    weight = robust_weights(image, a, seeds, gains);
  }
  return a;
}

namespace {

// Gauss-Newton over one particle's window at a time (fit_particles), in the
// model image of all the particles: `model` holds each at its current place.
struct WindowFit {
  WindowFit(const cv::Mat& frame, cv::Mat& model_image_of_all, const Appearance& appearance)
      : image(frame), model(model_image_of_all), a(appearance), rmax(appearance.rmax()) {}
  const cv::Mat& image;
  cv::Mat& model;
  const Appearance& a;
  double rmax;
  double c = 0;  // Tukey scale of the current sweep
  // The template's values over the particle's window, in for_window's order:
  // taking the particle out of the model image needs no second evaluation.
  std::vector<double> values, next_values;

  // Normal equations of one Gauss-Newton step over the particle's window at
  // its current place, the model image holding it there (added first when
  // add_to_model); `vals` filled. J = (-g dT/dx, -g dT/dy, T): the symmetric
  // 3 x 3 sums accumulated as scalars.
  void normal_equations(const ModelParticle& p, Eigen::Matrix3d& JtJ, Eigen::Vector3d& Jtr, std::vector<double>& vals,
                        bool add_to_model) {
    const ParticleTemplate t = particle_template(a, p.x, p.y);
    double sxx = 0, sxy = 0, sxv = 0, syy = 0, syv = 0, svv = 0, rx = 0, ry = 0, rv = 0;
    vals.clear();
    const double g = p.g;
    for_window(image.size(), p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
      double gx, gy;
      const double v = t.eval(dx, dy, &gx, &gy);
      vals.push_back(v);
      float& m = model.ptr<float>(i)[j];
      if (add_to_model) m += static_cast<float>(g * v);
      const double r = image.ptr<float>(i)[j] - m;
      if (!std::isfinite(r)) return;  // clipped pixel
      const double w = tukey_weight(r, c);
      if (w <= 0) return;
      const double jx = -g * gx, jy = -g * gy, wjx = w * jx, wjy = w * jy, wv = w * v;
      sxx += wjx * jx;
      sxy += wjx * jy;
      sxv += wjx * v;
      syy += wjy * jy;
      syv += wjy * v;
      svv += wv * v;
      rx += wjx * r;
      ry += wjy * r;
      rv += wv * r;
    });
    JtJ << sxx, sxy, sxv, sxy, syy, syv, sxv, syv, svv;
    Jtr << rx, ry, rv;
  }

  // Up to f.steps damped steps of particle p, the model image kept in step;
  // returns how far it moved (px, each step counted up to 1 px).
  double fit(ModelParticle& p, const FitSchedule& f) {
    Eigen::Matrix3d JtJ;
    Eigen::Vector3d Jtr;
    double total_move = 0;
    normal_equations(p, JtJ, Jtr, values, false);
    for (int step = 0; step < f.steps; ++step) {
      for (int d = 0; d < 3; ++d) JtJ(d, d) *= 1.0 + 1e-3;  // Levenberg damping
      Eigen::Vector3d delta = JtJ.ldlt().solve(Jtr);
      if (!delta.allFinite()) break;
      const double len = std::hypot(delta[0], delta[1]);
      if (len > 1.0) delta *= 1.0 / len;  // at most 1 px per step
      ModelParticle next = p;
      next.x += delta[0];
      next.y += delta[1];
      next.g = std::clamp(p.g + delta[2], 0.05, 20.0);
      // Replace this particle's contribution in the model image: out with
      // the cached values, in at the new place while the next step's normal
      // equations are gathered there.
      std::size_t q = 0;
      for_window(image.size(), p.x, p.y, rmax, [&](int i, int j, double, double) {
        model.at<float>(i, j) -= static_cast<float>(p.g * values[q++]);
      });
      normal_equations(next, JtJ, Jtr, next_values, true);
      std::swap(values, next_values);
      p = next;
      total_move += std::min(len, 1.0);
      if (len < 1e-3) break;
    }
    return total_move;
  }
};

// Each particle's quality: normalised cross-correlation of its window (image
// minus the neighbours' model) with its own template.
void correlate_with_templates(const cv::Mat& image, const cv::Mat& model, const Appearance& a,
                              std::vector<ModelParticle>& ps) {
  const double rmax = a.rmax();
  for (auto& p : ps) {
    const ParticleTemplate t = particle_template(a, p.x, p.y);
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int n = 0;
    for_window(image.size(), p.x, p.y, rmax, [&](int i, int j, double dx, double dy) {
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
    p.quality = ncc_from_sums(n, sa, sb, saa, sbb, sab);
  }
}

}  // namespace

void fit_particles(const cv::Mat& image, const Appearance& a, std::vector<ModelParticle>& ps, const FitSchedule& f,
                   cv::Mat* model_out) {
  if (a.empty() || ps.empty()) {
    if (model_out) *model_out = model_image(image.size(), a, ps);
    return;
  }
  cv::Mat model = model_image(image.size(), a, ps);
  WindowFit fit(image, model, a);
  std::vector<double> moved(ps.size(), 1.0);
  for (int sweep = 0; sweep < f.sweeps; ++sweep) {
    fit.c = (sweep == 0 ? f.first_robust_scale : f.robust_scale) * a.contrast;
    for (std::size_t k = 0; k < ps.size(); ++k) {
      if (ps[k].fixed || moved[k] < f.converged_px) continue;  // converged particles stay
      moved[k] = fit.fit(ps[k], f);
    }
  }
  correlate_with_templates(image, model, a, ps);
  if (model_out) *model_out = std::move(model);
}

namespace {

// The radial profile over a circular window of radius `reach` (px) in a
// (2 half + 1)^2 patch, made zero-mean inside the window (sum(T' I) then needs
// no mean of I); `mask` 1 inside. var_t <= 0: a flat profile, no template.
struct CircularTemplate {
  cv::Mat mask, tmpl;
  double n = 0, var_t = 0;  // pixels inside; sum of (T - mean T)^2 over them
};

CircularTemplate circular_template(const Appearance& a, double reach, int half) {
  Appearance a0 = a;  // the radial profile alone (a rendered appearance keeps one for this)
  a0.grids.clear();
  const ParticleTemplate radial = particle_template(a0, 0, 0);
  CircularTemplate c;
  c.mask = cv::Mat(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0));
  c.tmpl = c.mask.clone();
  double st = 0, stt = 0;
  for (int i = 0; i < c.mask.rows; ++i)
    for (int j = 0; j < c.mask.cols; ++j) {
      if (std::hypot(j - half, i - half) > reach) continue;
      const double v = radial.eval(j - half, i - half);
      c.mask.at<float>(i, j) = 1.0f;
      c.tmpl.at<float>(i, j) = static_cast<float>(v);
      c.n += 1;
      st += v;
      stt += v * v;
    }
  const double mean_t = st / c.n;
  c.var_t = stt - st * st / c.n;
  if (!(c.var_t > 0)) return c;
  for (int i = 0; i < c.mask.rows; ++i)
    for (int j = 0; j < c.mask.cols; ++j)
      if (c.mask.at<float>(i, j) > 0) c.tmpl.at<float>(i, j) -= static_cast<float>(mean_t);
  return c;
}

// Normalised cross-correlation of `image` with the template at every pixel at
// least `half` from the border (0 elsewhere, and where the image is flat).
cv::Mat correlation_image(const cv::Mat& image, const CircularTemplate& t, int half) {
  cv::Mat sti, si, sii, sq;
  cv::filter2D(image, sti, CV_32F, t.tmpl, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(image, si, CV_32F, t.mask, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::multiply(image, image, sq);
  cv::filter2D(sq, sii, CV_32F, t.mask, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat ncc(image.size(), CV_32F, cv::Scalar(0));
  for (int i = half; i < image.rows - half; ++i) {
    const float* a1 = sti.ptr<float>(i);
    const float* b1 = si.ptr<float>(i);
    const float* c1 = sii.ptr<float>(i);
    float* o = ncc.ptr<float>(i);
    for (int j = half; j < image.cols - half; ++j) {
      const double var_i = c1[j] - static_cast<double>(b1[j]) * b1[j] / t.n;
      o[j] = var_i > 1e-12 ? static_cast<float>(a1[j] / std::sqrt(var_i * t.var_t)) : 0.0f;
    }
  }
  return ncc;
}

struct Peak {
  double x, y, v;
};

// The local maxima of `ncc` (over a square of half side min_dist / 2) at or
// above threshold, at sub-pixel places, strongest first.
std::vector<Peak> correlation_peaks(const cv::Mat& ncc, double threshold, double min_dist) {
  const int q = std::max(1, static_cast<int>(std::floor(0.5 * min_dist)));
  cv::Mat peaks;
  cv::dilate(ncc, peaks, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * q + 1, 2 * q + 1)));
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
  return found;
}

}  // namespace

std::vector<Candidate> template_seeds(const cv::Mat& image, const Appearance& a, double threshold, double min_dist) {
  std::vector<Candidate> out;
  if (a.empty()) return out;
  // Normalised cross-correlation with the radial part over a circular window
  // (the disk and its edge): a square patch would reach into the neighbours'
  // disks in a dense packing and lower the score of every true centre.
  const double reach = std::min(a.rmax(), a.radius_px + 0.5 * a.edge_width_px + 1.0);
  const int half = std::max(2, static_cast<int>(std::ceil(reach)));
  if (image.rows <= 2 * half + 1 || image.cols <= 2 * half + 1) return out;
  const CircularTemplate t = circular_template(a, reach, half);
  if (!(t.var_t > 0)) return out;
  for (const auto& pk : correlation_peaks(correlation_image(image, t, half), threshold, min_dist)) {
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
