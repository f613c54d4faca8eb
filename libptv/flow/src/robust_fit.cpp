#include "ptv/flow/robust_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ptv/core/error.hpp"
#include "ptv/core/order_stats.hpp"

namespace ptv::flow {

namespace {

struct Line {
  double a = 0, b = 0;
};

// Weighted least squares for m = a + b x (x centred). False if singular.
bool wls(const std::vector<double>& x, std::span<const double> m, const std::vector<double>& w, Line& out) {
  double sw = 0, swx = 0, swxx = 0, swm = 0, swxm = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sw += w[i];
    swx += w[i] * x[i];
    swxx += w[i] * x[i] * x[i];
    swm += w[i] * m[i];
    swxm += w[i] * x[i] * m[i];
  }
  const double det = sw * swxx - swx * swx;
  if (!(det > 0) || !(sw > 0)) return false;
  out.b = (sw * swxm - swx * swm) / det;
  out.a = (swm - out.b * swx) / sw;
  return true;
}

// Slope between the medians of the first and last thirds: a start that
// ignores spikes.
Line median_line(const std::vector<double>& x, std::span<const double> m) {
  const std::size_t n = x.size(), k = std::max<std::size_t>(1, n / 3);
  std::vector<double> x1(x.begin(), x.begin() + k), x2(x.end() - k, x.end());
  std::vector<double> m1(m.begin(), m.begin() + k), m2(m.end() - k, m.end());
  Line l;
  const double dx = median(x2) - median(x1);
  l.b = dx > 0 ? (median(m2) - median(m1)) / dx : 0.0;
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = m[i] - l.b * x[i];
  l.a = median(std::move(r));
  return l;
}

double lag1(const std::vector<double>& u) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    den += u[i] * u[i];
    if (i > 0) num += u[i] * u[i - 1];
  }
  return den > 0 ? num / den : 0.0;
}

}  // namespace

namespace {

// Huber IRLS from a median-of-thirds line; returns the line, sets `scale` (1.4826 MAD of the residuals).
Line huber_line(const std::vector<double>& x, std::span<const double> m, const LineFitOptions& o, double& scale) {
  const std::size_t n = x.size();
  std::vector<double> r(n), w(n, 1.0);
  Line line = median_line(x, m);
  scale = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    for (std::size_t i = 0; i < n; ++i) r[i] = m[i] - line.a - line.b * x[i];
    scale = mad_sigma(r);
    const double c = o.huber_k * scale;
    for (std::size_t i = 0; i < n; ++i) w[i] = (c > 0 && std::fabs(r[i]) > c) ? c / std::fabs(r[i]) : 1.0;
    Line next;
    if (!wls(x, m, w, next)) break;
    const bool done = std::fabs(next.b - line.b) <= 1e-12 * (1 + std::fabs(line.b)) &&
                      std::fabs(next.a - line.a) <= 1e-12 * (1 + std::fabs(line.a));
    line = next;
    if (done) break;
  }
  return line;
}

// Correlated residuals: tau = S(0) / gamma(0), the scores' spectral density at
// zero frequency over their variance, from an autoregressive model AR(p)
// fitted by Burg's method (less biased than Yule-Walker for persistent noise),
// p <= max_order chosen by AIC: S(0) = E_p / A(1)^2 with A(z) = 1 + sum a_k z^k.
// An AR model represents white + AR(1) noise mixtures and periodic ringing (a
// pole pair at the ringing frequency, which adds little at zero frequency)
// alike. Returns tau (< 1 when ringing dominates the variance) and sets `order`.
double burg_tau(const std::vector<double>& psi, std::size_t max_order, std::size_t& order) {
  const std::size_t n = psi.size();
  const std::size_t pmax = std::min(max_order, n / 10);
  double g0 = 0;
  for (double p : psi) g0 += p * p;
  g0 /= static_cast<double>(n);
  // x_t + sum_j a_j x_{t-j} = e_t, innovation variance E.
  std::vector<double> fw(psi), bw(psi), a{1.0}, best_a{1.0};
  double E = g0, best_E = g0, best_aic = static_cast<double>(n) * std::log(g0);
  order = 0;
  for (std::size_t p = 1; p <= pmax; ++p) {
    double num = 0, den = 0;
    for (std::size_t i = p; i < n; ++i) {
      num += fw[i] * bw[i - 1];
      den += fw[i] * fw[i] + bw[i - 1] * bw[i - 1];
    }
    if (!(den > 0)) break;
    const double k = -2 * num / den;
    a.push_back(0.0);
    std::vector<double> an(a);
    for (std::size_t j = 0; j <= p; ++j) an[j] = a[j] + k * a[p - j];
    a = std::move(an);
    for (std::size_t i = n - 1; i >= p; --i) {
      const double fi = fw[i];
      fw[i] = fi + k * bw[i - 1];
      bw[i] = bw[i - 1] + k * fi;
    }
    E *= (1 - k * k);
    if (!(E > 0)) break;
    const double aic = static_cast<double>(n) * std::log(E) + 2.0 * static_cast<double>(p);
    if (aic < best_aic) {
      best_aic = aic;
      order = p;
      best_a = a;
      best_E = E;
    }
  }
  double poly = 0;
  for (double coef : best_a) poly += coef;  // A(1)
  poly = std::max(std::fabs(poly), 1e-3);
  return std::max(1e-3, best_E / (poly * poly) / g0);
}

// The Huber band's bread (psi' = 1 inside it): sums of 1, x, x^2 over the
// samples inside; the OLS bread when the band is degenerate.
struct Bread {
  double b00 = 0, b01 = 0, b11 = 0;
};
Bread huber_bread(const std::vector<double>& x, const std::vector<double>& r, double c, double sxx, std::size_t& outside) {
  Bread b;
  std::size_t inside = 0;
  outside = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (c > 0 && std::fabs(r[i]) > c) {
      ++outside;
      continue;
    }
    ++inside;
    b.b00 += 1;
    b.b01 += x[i];
    b.b11 += x[i] * x[i];
  }
  if (inside < 3 || !(b.b00 * b.b11 - b.b01 * b.b01 > 0)) {
    b.b00 = static_cast<double>(x.size());
    b.b01 = 0;
    for (double v : x) b.b01 += v;
    b.b11 = sxx;
  }
  return b;
}

}  // namespace

LineFit fit_line_robust(std::span<const double> t, std::span<const double> m, const LineFitOptions& o) {
  const std::size_t n = t.size();
  if (m.size() != n) throw InputError("fit_line_robust: time and mass differ in length");
  if (n < 3) throw InputError("fit_line_robust: need at least 3 samples, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(m[i])) throw NumericalError("fit_line_robust: non-finite sample");
  LineFit f;
  f.n = n;
  f.t_start_s = t.front();
  f.t_end_s = t.back();
  // Centre time (pairwise-free: values are bounded, n moderate; subtract t[0] first).
  double tm = 0;
  for (double v : t) tm += v - t[0];
  f.t_ref_s = t[0] + tm / static_cast<double>(n);
  std::vector<double> x(n), r(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = t[i] - f.t_ref_s;
  double sxx = 0;
  for (double v : x) sxx += v * v;
  if (!(sxx > 0)) throw InputError("fit_line_robust: all times are equal");

  double scale = 0;
  const Line line = huber_line(x, m, o, scale);
  for (std::size_t i = 0; i < n; ++i) r[i] = m[i] - line.a - line.b * x[i];
  f.intercept_g = line.a;
  f.slope_g_s = line.b;
  f.residual_scale_g = scale;

  // Huber scores psi (residuals clipped at the band), their white-noise SE.
  const double c = o.huber_k * scale;
  std::vector<double> psi(n);
  double ss = 0, spsi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    psi[i] = (!(c > 0) || std::fabs(r[i]) <= c) ? r[i] : std::copysign(c, r[i]);
    ss += r[i] * r[i];
    spsi += psi[i] * psi[i];
  }
  const Bread br = huber_bread(x, r, c, sxx, f.n_downweighted);
  f.residual_rms_g = std::sqrt(ss / static_cast<double>(n));
  const double dof = n > 2 ? static_cast<double>(n - 2) : 1.0;
  f.slope_stderr_white_g_s = std::sqrt(spsi / dof / sxx);

  // Correlated residuals inflate the independent-residual variance by tau.
  f.rho1 = lag1(psi);
  double tau = 1.0;
  if (o.integrated_autocorr) tau = *o.integrated_autocorr;
  else if (spsi > 0) tau = burg_tau(psi, static_cast<std::size_t>(o.max_ar_order), f.bandwidth);
  f.integrated_autocorr = tau;
  // Sandwich: bread from psi' (Huber band), meat from sum psi^2 * tau: for a
  // slowly varying design the slope variance is tau * sum x^2 psi^2 / B11^2.
  double meat11 = 0, meat00 = 0, meat01 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    meat00 += psi[i] * psi[i];
    meat01 += psi[i] * psi[i] * x[i];
    meat11 += psi[i] * psi[i] * x[i] * x[i];
  }
  const double scale_n = static_cast<double>(n) / dof * tau;
  const double o00 = meat00 * scale_n, o01 = meat01 * scale_n, o11 = meat11 * scale_n;
  const double det = br.b00 * br.b11 - br.b01 * br.b01;
  const double i00 = br.b11 / det, i01 = -br.b01 / det, i11 = br.b00 / det;
  const double v00 = i00 * (i00 * o00 + i01 * o01) + i01 * (i00 * o01 + i01 * o11);
  const double v11 = i01 * (i01 * o00 + i11 * o01) + i11 * (i01 * o01 + i11 * o11);
  f.slope_stderr_g_s = std::sqrt(std::max(0.0, v11));
  f.intercept_stderr_g = std::sqrt(std::max(0.0, v00));
  return f;
}

}  // namespace ptv::flow
