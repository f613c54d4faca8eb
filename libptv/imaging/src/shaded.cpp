// Front-lit steel spheres: a shaded-sphere appearance whose parameters are
// fitted to the footage (see ShadedParams in model.hpp).
//
// Why a physical model here: on a front-lit sphere the highlight sits towards
// the light and the rim on the far side fades into the background, so the
// visible outline is not centred on the sphere, and a template learned from
// detections around any centre estimate would reproduce that estimate's bias.
// The shading of a sphere, a function of its surface normal, pins the centre:
// the model is fitted to many spheres at once (light position, shading, rim,
// radius, blur, background), then every sphere's centre is fitted with it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "model.hpp"
#include "ptv/core/levenberg_marquardt.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/units.hpp"

namespace ptv::imaging::detail {

std::array<double, ShadedParams::kCount> ShadedParams::to_array() const {
  return {light_x, light_y, light_z, ambient, diffuse, specular, shininess, rim, rim_power, radius, blur, background, rim_diffuse, rim_diffuse_power};
}

ShadedParams ShadedParams::from_array(const std::array<double, kCount>& v) {
  ShadedParams s;
  s.light_x = v[0];
  s.light_y = v[1];
  s.light_z = v[2];
  s.ambient = v[3];
  s.diffuse = v[4];
  s.specular = v[5];
  s.shininess = v[6];
  s.rim = v[7];
  s.rim_power = v[8];
  s.radius = v[9];
  s.blur = v[10];
  s.background = v[11];
  s.rim_diffuse = v[12];
  s.rim_diffuse_power = v[13];
  return s;
}

namespace {

constexpr int kRadius = 9;  // index of ShadedParams::radius in to_array()

// The bounds that keep the parameters physical (and the fit away from
// degenerate corners), by index of to_array(); the radius's are r0 x these.
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::array<double, ShadedParams::kCount> kLower = {-kInf, -kInf, 10.0, 0.0, 0.0, 0.0, 1.0,
                                                             0.0, 0.2, 0.7, 0.05, -kInf, 0.0, 0.2};
constexpr std::array<double, ShadedParams::kCount> kUpper = {kInf, kInf, kInf, kInf, kInf, kInf, 1000.0,
                                                             1.0, 12.0, 1.3, 4.0, kInf, 1.0, 12.0};
double lower_bound(int c, double r0) { return c == kRadius ? kLower[c] * r0 : kLower[c]; }
double upper_bound(int c, double r0) { return c == kRadius ? kUpper[c] * r0 : kUpper[c]; }

ShadedParams clamp_params(const ShadedParams& s, double r0) {
  auto v = s.to_array();
  for (int c = 0; c < ShadedParams::kCount; ++c) v[c] = std::clamp(v[c], lower_bound(c, r0), upper_bound(c, r0));
  return ShadedParams::from_array(v);
}

struct Light {
  double lx, ly, lz, hx, hy, hz;  // unit vectors to the light and the half vector
};

Light light_at(const ShadedParams& s, double cx, double cy) {
  double lx = s.light_x - cx, ly = s.light_y - cy, lz = s.light_z;
  const double ln = std::sqrt(lx * lx + ly * ly + lz * lz);
  lx /= ln;
  ly /= ln;
  lz /= ln;
  double hx = lx, hy = ly, hz = lz + 1.0;  // view direction (0, 0, 1)
  const double hn = std::sqrt(hx * hx + hy * hy + hz * hz);
  return {lx, ly, lz, hx / hn, hy / hn, hz / hn};
}

// The shading's terms at each sample of a lattice of spacing h centred on the
// sphere (n x n samples, n odd), those the parameters multiply: with nz the
// normal's z, A = (1 - nz)^rim_power, B = (1 - nz)^rim_diffuse_power, ndl = n.l,
// C = (n.h)^shininess, the sphere minus the background is
//   in * ((ambient - background) (1 - rim A) + diffuse (1 - rim_diffuse B) ndl + specular C).
// Kept apart so that the fit's derivatives in the linear parameters and the
// exponents need no new powers (d/dp x^p = x^p ln x); the logs are kept too.
// The ambient body fades to the background at the limb, the diffuse term to
// zero (the frame's black level, the stretch's 1st percentile): with the
// bounds held (hold_at_bounds) this fits both renderers' rims (docs/imaging.md).
struct SurfaceTerms {
  int n = 0;
  std::vector<int> inside;  // lattice index i * n + j of the samples inside the disk
  std::vector<double> nx, ny, nz, A, B, ndl, C, ln_rim, ln_ndh;  // per inside sample
};

// The light-dependent terms (ndl, C, ln_ndh) of t's samples for the light L.
void light_terms(const ShadedParams& s, const Light& L, SurfaceTerms& t) {
  const std::size_t m = t.inside.size();
  t.ndl.resize(m);
  t.C.resize(m);
  t.ln_ndh.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    t.ndl[k] = std::max(0.0, t.nx[k] * L.lx + t.ny[k] * L.ly + t.nz[k] * L.lz);
    const double ndh = std::max(0.0, t.nx[k] * L.hx + t.ny[k] * L.hy + t.nz[k] * L.hz);
    t.ln_ndh[k] = ndh > 0 ? std::log(ndh) : 0.0;
    t.C[k] = ndh > 0 ? std::exp(s.shininess * t.ln_ndh[k]) : 0.0;
  }
}

SurfaceTerms surface_terms(const ShadedParams& s, const Light& L, double h, int n) {
  SurfaceTerms t;
  t.n = n;
  const double o = 0.5 * (n - 1), r2 = s.radius * s.radius;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double ux = (j - o) * h, uy = (i - o) * h;
      if (!(ux * ux + uy * uy < r2)) continue;
      const double nx = ux / s.radius, ny = uy / s.radius;
      const double nz = std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny));
      const double ln_rim = 1.0 - nz > 0 ? std::log(1.0 - nz) : 0.0;
      t.inside.push_back(i * n + j);
      t.nx.push_back(nx);
      t.ny.push_back(ny);
      t.nz.push_back(nz);
      t.ln_rim.push_back(ln_rim);
      t.A.push_back(1.0 - nz > 0 ? std::exp(s.rim_power * ln_rim) : 0.0);
      t.B.push_back(1.0 - nz > 0 ? std::exp(s.rim_diffuse_power * ln_rim) : 0.0);
    }
  light_terms(s, L, t);
  return t;
}

// The lattice with value(k) at the inside samples, 0 elsewhere.
template <class Value>
cv::Mat lattice_of(const SurfaceTerms& t, Value value) {
  cv::Mat f(t.n, t.n, CV_32F, cv::Scalar(0));
  auto* out = f.ptr<float>();
  for (std::size_t k = 0; k < t.inside.size(); ++k) out[t.inside[k]] = static_cast<float>(value(k));
  return f;
}

// The sphere minus the background at the lattice's samples (before blur).
cv::Mat sphere_lattice(const ShadedParams& s, const SurfaceTerms& t) {
  return lattice_of(t, [&](std::size_t k) {
    const double ambient = (1.0 - s.rim * t.A[k]) * (s.ambient - s.background) + s.background;
    const double diffuse = (1.0 - s.rim_diffuse * t.B[k]) * s.diffuse * t.ndl[k];
    return ambient + diffuse + s.specular * t.C[k] - s.background;
  });
}

// What the camera makes of a lattice: Gaussian blur, then the pixel's 1 x 1
// box (trapezoidal over 1/h samples). Both linear: a derivative lattice goes
// through them as the lattice does.
cv::Mat blur_and_box(const cv::Mat& f, double blur, double h) {
  cv::Mat g;
  cv::GaussianBlur(f, g, cv::Size(), blur / h, blur / h, cv::BORDER_CONSTANT);
  const int m = std::max(1, static_cast<int>(std::lround(1.0 / h)));
  cv::Mat box(1, m + 1, CV_32F, cv::Scalar(1.0f / m));
  box.at<float>(0, 0) = box.at<float>(0, m) = 0.5f / m;
  cv::Mat out;
  cv::sepFilter2D(g, out, CV_32F, box, box, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
  return out;
}

// The sphere minus the background on a lattice of spacing h centred on the
// sphere (n x n samples, n odd), as the camera sees it.
cv::Mat render_lattice(const ShadedParams& s, const Light& L, double h, int n) {
  return blur_and_box(sphere_lattice(s, surface_terms(s, L, h, n)), s.blur, h);
}

// One sphere's contribution (minus background) at the pixels of its window,
// rendered at its own position (light direction and sub-pixel offset).
struct Window {
  std::vector<int> pixel;     // i * width + j
  std::vector<double> du, dv;  // offset of the pixel from the window's reference centre
};

// A lattice at h = 1/4 px around the sphere, reaching past its window by the blur.
constexpr double kLatticeH = 0.25;
int lattice_samples(const ShadedParams& s) {
  const double reach = s.radius + 3.0 * s.blur + 2.0;
  return 2 * static_cast<int>(std::ceil(reach / kLatticeH)) + 1;
}

// The lattice `lat` (centred on the sphere) sampled bilinearly at the window's
// pixels, the sphere moved by (ex, ey) from where the window was cut.
void sample_window(const cv::Mat& lat, const Window& w, double ex, double ey, std::vector<double>& out) {
  const int n = lat.rows;
  const double o = 0.5 * (n - 1);
  out.resize(w.pixel.size());
  for (std::size_t q = 0; q < w.pixel.size(); ++q) {
    const double fx = (w.du[q] - ex) / kLatticeH + o, fy = (w.dv[q] - ey) / kLatticeH + o;
    if (!(fx >= 0 && fy >= 0 && fx < n - 1 && fy < n - 1)) {
      out[q] = 0;
      continue;
    }
    const int j = static_cast<int>(fx), i = static_cast<int>(fy);
    const double ax = fx - j, ay = fy - i;
    out[q] = (1 - ay) * ((1 - ax) * lat.at<float>(i, j) + ax * lat.at<float>(i, j + 1)) +
             ay * ((1 - ax) * lat.at<float>(i + 1, j) + ax * lat.at<float>(i + 1, j + 1));
  }
}

// The sphere whose window was cut at (cx, cy), moved by (ex, ey), at the window's pixels.
void render_window(const ShadedParams& s, double cx, double cy, double ex, double ey, const Window& w,
                   std::vector<double>& out) {
  sample_window(render_lattice(s, light_at(s, cx + ex, cy + ey), kLatticeH, lattice_samples(s)), w, ex, ey, out);
}

// The pixels within `reach` of p's centre (finite ones), and there the image
// minus the other spheres' light.
void cut_window(const cv::Mat& image, const cv::Mat& others, const ModelParticle& p, double reach, Window& w,
                std::vector<double>& target) {
  for (int i = std::max(0, static_cast<int>(std::ceil(p.y - reach)));
       i <= std::min(image.rows - 1, static_cast<int>(std::floor(p.y + reach))); ++i)
    for (int j = std::max(0, static_cast<int>(std::ceil(p.x - reach)));
         j <= std::min(image.cols - 1, static_cast<int>(std::floor(p.x + reach))); ++j) {
      if (std::hypot(j - p.x, i - p.y) >= reach || !std::isfinite(image.at<float>(i, j))) continue;
      w.pixel.push_back(i * image.cols + j);
      w.du.push_back(j - p.x);
      w.dv.push_back(i - p.y);
      target.push_back(image.at<float>(i, j) - others.at<float>(i, j));
    }
}

}  // namespace

ShadedParams initial_shaded(const cv::Mat& image, const std::vector<Candidate>& particles, double r0) {
  ShadedParams s;
  s.radius = r0;
  // Background: the dark gaps between front-lit spheres, a low percentile.
  std::vector<float> v;
  const int step = std::max(1, static_cast<int>(std::sqrt(image.total() / 40000.0)));
  for (int i = 0; i < image.rows; i += step)
    for (int j = 0; j < image.cols; j += step) v.push_back(image.at<float>(i, j));
  std::nth_element(v.begin(), v.begin() + v.size() / 20, v.end());
  s.background = v[v.size() / 20];
  // Highlights: the brightest point inside each sphere (smoothed), whose offset
  // from the centre is R h_xy; the light lies on the reflection of the view
  // direction about h. The point nearest all those lines is the light.
  cv::Mat smooth;
  cv::GaussianBlur(image, smooth, cv::Size(), 1.0);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<double> body, peak;
  for (const auto& p : particles) {
    double best = -1, bx = 0, by = 0, sum = 0;
    int n = 0;
    const int rr = static_cast<int>(0.8 * r0);
    for (int di = -rr; di <= rr; ++di)
      for (int dj = -rr; dj <= rr; ++dj) {
        const int i = static_cast<int>(std::lround(p.y)) + di, j = static_cast<int>(std::lround(p.x)) + dj;
        if (i < 0 || j < 0 || i >= image.rows || j >= image.cols || di * di + dj * dj > rr * rr) continue;
        const float val = smooth.at<float>(i, j);
        sum += val;
        ++n;
        if (val > best) {
          best = val;
          bx = j - p.x;
          by = i - p.y;
        }
      }
    if (n == 0) continue;
    body.push_back(sum / n);
    peak.push_back(best);
    const double hx = bx / r0, hy = by / r0, h2 = hx * hx + hy * hy;
    if (h2 >= 0.9) continue;
    const double hz = std::sqrt(1 - h2);
    const Eigen::Vector3d l(2 * hz * hx, 2 * hz * hy, 2 * hz * hz - 1);  // reflect (0,0,1) about h
    if (l.z() <= 0.05) continue;
    const Eigen::Vector3d d = l.normalized(), c(p.x, p.y, 0);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * c;
  }
  const Eigen::Vector3d L = A.ldlt().solve(b);
  const double extent = std::max(image.cols, image.rows);
  if (L.allFinite() && L.z() > 0.2 * extent && L.z() < 50 * extent) {
    s.light_x = L.x();
    s.light_y = L.y();
    s.light_z = L.z();
  } else {
    s.light_x = 0.5 * image.cols;
    s.light_y = 0.5 * image.rows;
    s.light_z = 3 * extent;
  }
  auto median_or_0 = [](const std::vector<double>& x) { return x.empty() ? 0.0 : median_high(x); };
  const double m = std::max(1e-3, median_or_0(body) - s.background);
  s.ambient = s.background + 0.3 * m;
  s.diffuse = 0.8 * m;
  s.specular = std::max(0.0, median_or_0(peak) - median_or_0(body));
  return s;
}

namespace {

// One subset sphere's unknowns in the shading fit: its centre's offset from
// where its window was cut, and its gain.
struct LocalPose {
  double ex = 0, ey = 0, g = 1;
};

// The shading fit's data: a residual window per subset sphere (pixels within
// R + 2 px of its centre, fixed pixel sets; the centres move inside them) and
// there the image minus the other spheres' light.
struct ShadedProblem {
  std::vector<Window> windows;
  std::vector<std::vector<double>> target;
  std::vector<std::size_t> offset;  // first residual of each window; offset.back() = all
  std::vector<double> cx, cy;       // where each window was cut, px

  ShadedProblem(const cv::Mat& image, const std::vector<ModelParticle>& ps, const std::vector<int>& subset,
                const cv::Mat& others, double reach) {
    const std::size_t m = subset.size();
    windows.resize(m);
    target.resize(m);
    offset.assign(m + 1, 0);
    for (std::size_t q = 0; q < m; ++q) {
      const auto& p = ps[static_cast<std::size_t>(subset[q])];
      cut_window(image, others, p, reach, windows[q], target[q]);
      cx.push_back(p.x);
      cy.push_back(p.y);
      offset[q + 1] = offset[q] + windows[q].pixel.size();
    }
  }
  std::size_t spheres() const { return windows.size(); }
  int rows() const { return static_cast<int>(offset.back()); }

  // Image minus model over window q, the sphere at offset l.
  void window_residual(const ShadedParams& s, std::size_t q, const LocalPose& l, std::vector<double>& r) const {
    std::vector<double> vals;
    render_window(s, cx[q], cy[q], l.ex, l.ey, windows[q], vals);
    r.resize(vals.size());
    for (std::size_t e = 0; e < vals.size(); ++e) r[e] = target[q][e] - s.background - l.g * vals[e];
  }
  void residuals(const ShadedParams& s, const std::vector<LocalPose>& L, Eigen::VectorXd& r) const {
    r.resize(rows());
    std::vector<double> rq;
    for (std::size_t q = 0; q < spheres(); ++q) {
      window_residual(s, q, L[q], rq);
      for (std::size_t e = 0; e < rq.size(); ++e) r[static_cast<Eigen::Index>(offset[q] + e)] = rq[e];
    }
  }
};

constexpr int kShading = ShadedParams::kCount;

// Sphere q's rows of the Jacobian of the residuals (target - background - g
// vals): Jg in the shading parameters, Jl in its own pose (ex, ey, g). The
// linear parameters and the exponents are differentiated through the surface
// terms (the blur and the pixel box are linear); the light, the radius, the
// blur and the centre by a forward difference (the centre's with the sphere
// rendered again where it moved, the light's direction turning with it); the
// gain exactly. A held radius gets a zero column.
void sphere_jacobian(const ShadedProblem& pr, const ShadedParams& cur, std::size_t q, const LocalPose& l,
                     bool fix_radius, Eigen::MatrixXd& Jg, Eigen::MatrixXd& Jl) {
  const Window& w = pr.windows[q];
  const int n = lattice_samples(cur);
  const Light light = light_at(cur, pr.cx[q] + l.ex, pr.cy[q] + l.ey);
  const SurfaceTerms t = surface_terms(cur, light, kLatticeH, n);
  const cv::Mat f = sphere_lattice(cur, t);
  std::vector<double> vals, d;
  sample_window(blur_and_box(f, cur.blur, kLatticeH), w, l.ex, l.ey, vals);
  const auto len = static_cast<Eigen::Index>(vals.size());
  Jg.setZero(len, kShading);
  Jl.resize(len, 3);
  const auto column = [&](int c) {
    for (Eigen::Index e = 0; e < len; ++e) Jg(e, c) = -l.g * d[static_cast<std::size_t>(e)];
  };
  const auto through_terms = [&](int c, auto value) {
    sample_window(blur_and_box(lattice_of(t, value), cur.blur, kLatticeH), w, l.ex, l.ey, d);
    column(c);
  };
  const auto& s = cur;
  through_terms(3, [&](std::size_t k) { return 1.0 - s.rim * t.A[k]; });                                  // ambient
  through_terms(4, [&](std::size_t k) { return (1.0 - s.rim_diffuse * t.B[k]) * t.ndl[k]; });            // diffuse
  through_terms(5, [&](std::size_t k) { return t.C[k]; });                                                // specular
  through_terms(6, [&](std::size_t k) { return s.specular * t.C[k] * t.ln_ndh[k]; });                     // shininess
  const double body = s.ambient - s.background;
  through_terms(7, [&](std::size_t k) { return -body * t.A[k]; });                                         // rim
  through_terms(8, [&](std::size_t k) { return -body * s.rim * t.A[k] * t.ln_rim[k]; });                  // rim_power
  through_terms(11, [&](std::size_t k) { return -(1.0 - s.rim * t.A[k]); });                               // background
  for (Eigen::Index e = 0; e < len; ++e) Jg(e, 11) -= 1.0;  // ... and the residual's own - background
  through_terms(12, [&](std::size_t k) { return -s.diffuse * t.B[k] * t.ndl[k]; });                       // rim_diffuse
  through_terms(13, [&](std::size_t k) { return -s.diffuse * s.rim_diffuse * t.B[k] * t.ln_rim[k] * t.ndl[k]; });
  // Forward differences: light (0-2), radius (9), blur (10).
  const auto base = cur.to_array();
  const double scale[kShading] = {100, 100, 100, 0.05, 0.05, 0.05, 5, 0.05, 0.2, 0.05, 0.05, 0.01, 0.05, 0.2};
  for (int c : {0, 1, 2, 9, 10}) {
    if (fix_radius && c == kRadius) continue;
    auto v = base;
    const double step = 1e-3 * std::max(std::abs(v[c]), scale[c] * 10);
    v[c] += step;
    const ShadedParams moved = ShadedParams::from_array(v);
    cv::Mat lat;
    if (c <= 2) {
      SurfaceTerms lit = t;
      light_terms(moved, light_at(moved, pr.cx[q] + l.ex, pr.cy[q] + l.ey), lit);
      lat = blur_and_box(sphere_lattice(moved, lit), moved.blur, kLatticeH);
    } else if (c == 10 && lattice_samples(moved) == n) {
      lat = blur_and_box(f, moved.blur, kLatticeH);
    } else {
      lat = render_lattice(moved, light_at(moved, pr.cx[q] + l.ex, pr.cy[q] + l.ey), kLatticeH, lattice_samples(moved));
    }
    sample_window(lat, w, l.ex, l.ey, d);
    for (std::size_t e = 0; e < d.size(); ++e) d[e] = (d[e] - vals[e]) / step;
    column(c);
  }
  // The pose: the sphere rendered moved, and the gain.
  constexpr double kShift = 1e-3;
  for (int c = 0; c < 2; ++c) {
    const double ex = l.ex + (c == 0 ? kShift : 0.0), ey = l.ey + (c == 1 ? kShift : 0.0);
    render_window(cur, pr.cx[q], pr.cy[q], ex, ey, w, d);
    for (Eigen::Index e = 0; e < len; ++e)
      Jl(e, c) = -l.g * (d[static_cast<std::size_t>(e)] - vals[static_cast<std::size_t>(e)]) / kShift;
  }
  for (Eigen::Index e = 0; e < len; ++e) Jl(e, 2) = -vals[static_cast<std::size_t>(e)];
}

// Normal equations of the joint step, block-arrow: [G  B; B^T  D] with the
// shading first and D block diagonal (3 x 3 per sphere: its own window only).
void joint_normal_equations(const ShadedProblem& pr, const ShadedParams& cur, const std::vector<LocalPose>& local,
                            const Eigen::VectorXd& r, bool fix_radius, Eigen::MatrixXd& N, Eigen::VectorXd& rhs) {
  const int nu = kShading + 3 * static_cast<int>(pr.spheres());
  N = Eigen::MatrixXd::Zero(nu, nu);
  rhs = Eigen::VectorXd::Zero(nu);
  Eigen::MatrixXd Jg, Jl;
  for (std::size_t q = 0; q < pr.spheres(); ++q) {
    sphere_jacobian(pr, cur, q, local[q], fix_radius, Jg, Jl);
    const auto b0 = static_cast<Eigen::Index>(pr.offset[q]);
    const auto len = Jg.rows();
    const auto rq = r.segment(b0, len);
    N.topLeftCorner(kShading, kShading) += Jg.transpose() * Jg;
    rhs.head(kShading) -= Jg.transpose() * rq;
    const int u = kShading + 3 * static_cast<int>(q);
    N.block(u, u, 3, 3) = Jl.transpose() * Jl;
    N.block(0, u, kShading, 3) = Jg.transpose() * Jl;
    N.block(u, 0, 3, kShading) = N.block(0, u, kShading, 3).transpose();
    rhs.segment(u, 3) = -Jl.transpose() * rq;
  }
  if (fix_radius) N(kRadius, kRadius) = 1.0;  // held: its step solves to 0
}

// Holds each shading parameter that sits on a bound the descent direction
// (rhs = -J^T r) pushes it past: its step solves to 0. Without this the steps
// are clamped after the solve, each trial then differs from the step the
// normal equations predicted, and the damping grows until the fit stalls
// (seen with the rim, its power and the blur on their bounds).
void hold_at_bounds(const ShadedParams& cur, double r0, Eigen::MatrixXd& N, Eigen::VectorXd& rhs) {
  const auto v = cur.to_array();
  for (int c = 0; c < kShading; ++c) {
    const bool pushed_down = v[c] <= lower_bound(c, r0) && rhs[c] < 0;
    const bool pushed_up = v[c] >= upper_bound(c, r0) && rhs[c] > 0;
    if (!pushed_down && !pushed_up) continue;
    N.row(c).setZero();
    N.col(c).setZero();
    N(c, c) = 1.0;
    rhs[c] = 0.0;
  }
}

// The state a trial step `delta` leads to (parameters kept physical, centres
// within 2 px of where their windows were cut).
void apply_step(const Eigen::VectorXd& delta, double r0, const ShadedParams& cur, const std::vector<LocalPose>& local,
                ShadedParams& trial, std::vector<LocalPose>& trial_local) {
  auto v = cur.to_array();
  for (int c = 0; c < kShading; ++c) v[c] += delta[c];
  trial = clamp_params(ShadedParams::from_array(v), r0);
  trial_local = local;
  for (std::size_t q = 0; q < local.size(); ++q) {
    const int u = kShading + 3 * static_cast<int>(q);
    trial_local[q].ex = std::clamp(local[q].ex + delta[u], -2.0, 2.0);
    trial_local[q].ey = std::clamp(local[q].ey + delta[u + 1], -2.0, 2.0);
    trial_local[q].g = std::clamp(local[q].g + delta[u + 2], 0.2, 5.0);
  }
}

}  // namespace

ShadedParams fit_shaded(const cv::Mat& image, std::vector<ModelParticle>& ps, const std::vector<int>& subset,
                        const cv::Mat& others, const ShadedParams& start, bool fix_radius, int iterations) {
  const double r0 = start.radius;
  const ShadedProblem pr(image, ps, subset, others, r0 + 2.0);
  // Unknowns: the shading parameters, then each subset sphere's pose. Fitting
  // the centres together with the shading avoids a slow zig-zag between the
  // two (centres biased by the old shading, shading adapted to biased centres).
  std::vector<LocalPose> local(pr.spheres());
  for (std::size_t q = 0; q < local.size(); ++q) local[q].g = ps[static_cast<std::size_t>(subset[q])].g;
  ShadedParams cur = clamp_params(start, r0);
  Eigen::VectorXd r, r_try;
  pr.residuals(cur, local, r);
  double cost = r.squaredNorm();
  double lambda = 1e-2;
  Eigen::MatrixXd N;
  Eigen::VectorXd rhs;
  for (int it = 0; it < iterations; ++it) {
    joint_normal_equations(pr, cur, local, r, fix_radius, N, rhs);
    hold_at_bounds(cur, r0, N, rhs);
    // Lambda / 3 on success (not below 1e-6), x 4 on failure, 6 tries.
    constexpr LmSchedule kSchedule{.down = 3, .min_lambda = 1e-6, .up = 4, .max_tries = 6, .diagonal_floor = 1e-12};
    const bool improved = lm_iteration(N, rhs, lambda, kSchedule, [&](const Eigen::VectorXd& delta) {
      if (!delta.allFinite()) return LmStep::stop;
      ShadedParams trial;
      std::vector<LocalPose> trial_local;
      apply_step(delta, r0, cur, local, trial, trial_local);
      pr.residuals(trial, trial_local, r_try);
      const double c_try = r_try.squaredNorm();
      if (!(c_try < cost)) return LmStep::rejected;
      const double gain = (cost - c_try) / cost;
      cur = trial;
      local = std::move(trial_local);
      r = r_try;
      cost = c_try;
      if (gain < 1e-7) it = iterations;  // converged
      return LmStep::accepted;
    });
    if (!improved) break;
  }
  for (std::size_t q = 0; q < local.size(); ++q) {
    auto& p = ps[static_cast<std::size_t>(subset[q])];
    p.x += local[q].ex;
    p.y += local[q].ey;
    p.g = local[q].g;
  }
  return cur;
}

Appearance rendered_appearance(const ShadedParams& s, const cv::Size& frame, int tiles, double rmax_px) {
  Appearance a;
  a.has_shaded = true;
  a.shaded = s;
  a.tiles = std::max(1, tiles);
  a.frame_w = frame.width;
  a.frame_h = frame.height;
  a.background = s.background;
  a.grid_h = 0.125;
  a.h = 0.25;
  a.n_knots = static_cast<int>(std::ceil(rmax_px / a.h)) + 1;
  const int n = 2 * static_cast<int>(std::ceil((rmax_px + 1.0) / a.grid_h)) + 1;
  for (int ty = 0; ty < a.tiles; ++ty)
    for (int tx = 0; tx < a.tiles; ++tx) {
      // Tile centres where tile_weights puts them.
      const double cx = (tx + 0.5) * frame.width / a.tiles, cy = (ty + 0.5) * frame.height / a.tiles;
      cv::Mat v = render_lattice(s, light_at(s, cx, cy), a.grid_h, n);
      cv::Mat gx, gy;
      cv::Sobel(v, gx, CV_32F, 1, 0, 1, 0.5 / a.grid_h);  // central differences, per px
      cv::Sobel(v, gy, CV_32F, 0, 1, 1, 0.5 / a.grid_h);
      // Beyond rmax the template is zero (the fits' windows end there).
      const double o = 0.5 * (n - 1);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (std::hypot(j - o, i - o) * a.grid_h >= rmax_px) v.at<float>(i, j) = gx.at<float>(i, j) = gy.at<float>(i, j) = 0;
      cv::Mat g;
      cv::merge(std::vector<cv::Mat>{v, gx, gy}, g);
      a.grids.push_back(g);
    }
  // Radial profile (seeding, reporting): azimuthal mean of the central tile's grid.
  const cv::Mat& centre = a.grids[static_cast<std::size_t>((a.tiles / 2) * a.tiles + a.tiles / 2)];
  a.coef.assign(static_cast<std::size_t>(a.n_knots), 0.0);
  const double o = 0.5 * (centre.cols - 1);
  for (int k = 0; k + 1 < a.n_knots; ++k) {
    const double rho = k * a.h;
    double sum = 0;
    constexpr int kAngles = 64;
    for (int q = 0; q < kAngles; ++q) {
      const double t = 2 * units::pi * q / kAngles;
      const double fx = rho * std::cos(t) / a.grid_h + o, fy = rho * std::sin(t) / a.grid_h + o;
      const int j = static_cast<int>(fx), i = static_cast<int>(fy);
      if (j < 0 || i < 0 || j + 1 >= centre.cols || i + 1 >= centre.rows) continue;
      const double ax = fx - j, ay = fy - i;
      auto at = [&](int ii, int jj) { return centre.at<cv::Vec3f>(ii, jj)[0]; };
      sum += (1 - ay) * ((1 - ax) * at(i, j) + ax * at(i, j + 1)) + ay * ((1 - ax) * at(i + 1, j) + ax * at(i + 1, j + 1));
    }
    a.coef[static_cast<std::size_t>(k)] = sum / kAngles;
  }
  // Characteristic radius and contrast from that profile.
  double peak = 0;
  for (double c : a.coef) peak = std::max(peak, std::abs(c));
  a.contrast = peak;
  a.radius_px = s.radius;
  a.edge_width_px = 2.56 * s.blur;  // 10-90% width of a Gaussian-blurred step
  return a;
}

}  // namespace ptv::imaging::detail
