#include "ptv/flow/beverloo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Dense>

#include "ptv/core/error.hpp"
#include "ptv/core/levenberg_marquardt.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/units.hpp"

namespace ptv::flow {

namespace {
// C-independent prefactor (phi_b / a) sqrt(g), 1/(mm^1.5 s).
double prefactor(const BeverlooOptions& o) {
  const double a = units::pi * o.diameter_mm * o.diameter_mm / 4.0;
  return o.phi_b / a * std::sqrt(units::g_mm_s2);
}
}  // namespace

double beverloo_q_grains_s(double W_mm, double C, double k, const BeverlooOptions& o) {
  const double gap = W_mm - k * o.diameter_mm;
  if (!(gap > 0)) return 0.0;
  return C * prefactor(o) * std::pow(gap, 1.5);
}

namespace {

// Checks the points; returns the distinct widths, whether every point has a
// sigma, and the smallest width.
struct PointSet {
  std::set<double> widths;
  bool all_sigma = false;
  double w_min = std::numeric_limits<double>::infinity();
};
PointSet check_points(const std::vector<BeverlooPoint>& pts) {
  PointSet ps;
  ps.all_sigma = !pts.empty();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    const std::string where = "Beverloo point " + std::to_string(i) + " (W = " + format_exact(p.W_mm) + " mm)";
    if (!std::isfinite(p.W_mm) || p.W_mm <= 0) throw InputError(describe(where, "W must be a positive number"));
    if (!std::isfinite(p.q_grains_s) || p.q_grains_s <= 0)
      throw InputError(describe(where, "flow rate must be positive, got " + format_exact(p.q_grains_s) + " grains/s"));
    if (p.sigma && (!std::isfinite(*p.sigma) || *p.sigma <= 0))
      throw InputError(describe(where, "sigma must be positive, got " + format_exact(*p.sigma)));
    ps.all_sigma = ps.all_sigma && p.sigma.has_value();
    ps.widths.insert(p.W_mm);
    ps.w_min = std::min(ps.w_min, p.W_mm);
  }
  if (ps.widths.size() < 3) {
    std::string list;
    for (double w : ps.widths) list += (list.empty() ? "" : ", ") + format_exact(w);
    throw InputError("Beverloo fit: needs flow rates at >= 3 distinct exit widths W to fit C and k, got " +
                     std::to_string(ps.widths.size()) + (list.empty() ? "" : " (" + list + " mm)"));
  }
  return ps;
}

// Weighted least squares of Q = C A (W - k d)^1.5 in (C, k), keeping W - k d > 0.
class BeverlooProblem {
 public:
  BeverlooProblem(const std::vector<BeverlooPoint>& pts, const BeverlooOptions& o, bool weighted)
      : pts_(pts), d_(o.diameter_mm), A_(prefactor(o)), wt_(static_cast<Eigen::Index>(pts.size())),
        J_(static_cast<Eigen::Index>(pts.size()), 2) {
    for (std::size_t i = 0; i < pts.size(); ++i)
      wt_(static_cast<Eigen::Index>(i)) = weighted ? 1.0 / (*pts[i].sigma * *pts[i].sigma) : 1.0;
  }
  void residuals(double C, double k, Eigen::VectorXd& r) const {
    r.resize(static_cast<Eigen::Index>(pts_.size()));
    for (std::size_t i = 0; i < pts_.size(); ++i)
      r(static_cast<Eigen::Index>(i)) = pts_[i].q_grains_s - C * A_ * std::pow(pts_[i].W_mm - k * d_, 1.5);
  }
  double cost(const Eigen::VectorXd& r) const { return (r.array().square() * wt_.array()).sum(); }
  // Q is linear in C: the best C for a given k.
  double best_c(double k) const {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const double f = A_ * std::pow(pts_[i].W_mm - k * d_, 1.5);
      num += wt_(static_cast<Eigen::Index>(i)) * f * pts_[i].q_grains_s;
      den += wt_(static_cast<Eigen::Index>(i)) * f * f;
    }
    return num / den;
  }
  // J^T W J at (C, k); also stores J.
  Eigen::Matrix2d normal_matrix(double C, double k) {
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const double gap = pts_[i].W_mm - k * d_;
      J_(static_cast<Eigen::Index>(i), 0) = A_ * std::pow(gap, 1.5);             // dQ/dC
      J_(static_cast<Eigen::Index>(i), 1) = -1.5 * C * A_ * std::sqrt(gap) * d_;  // dQ/dk
    }
    return J_.transpose() * wt_.asDiagonal() * J_;
  }
  Eigen::Vector2d gradient(const Eigen::VectorXd& r) const {
    return J_.transpose() * (wt_.array() * r.array()).matrix();
  }

 private:
  const std::vector<BeverlooPoint>& pts_;
  double d_, A_;
  Eigen::VectorXd wt_;
  Eigen::MatrixXd J_;
};

}  // namespace

BeverlooFit fit_beverloo(const std::vector<BeverlooPoint>& pts, const BeverlooOptions& o) {
  require_positive(o.diameter_mm, "beverloo.diameter_mm");
  require_positive(o.phi_b, "beverloo.phi_b");
  if (o.phi_b > 1) throw ConfigError(describe("beverloo.phi_b", "must be <= 1, got " + format_exact(o.phi_b)));
  const PointSet ps = check_points(pts);
  const std::size_t n = pts.size();
  const double k_max = ps.w_min / o.diameter_mm;  // W - k d must stay > 0 for every point
  BeverlooProblem P(pts, o, ps.all_sigma);

  // Levenberg-Marquardt from k_start (or half of k_max) with the best C for it.
  double k = std::min(o.k_start, 0.5 * k_max);
  double C = P.best_c(k);
  Eigen::VectorXd r;
  P.residuals(C, k, r);
  double chi2 = P.cost(r), lambda = 1e-3;
  BeverlooFit fit;
  bool converged = false;
  for (int it = 0; it < o.max_iterations && !converged; ++it) {
    fit.iterations = it + 1;
    const Eigen::Matrix2d H = P.normal_matrix(C, k);
    const Eigen::Vector2d g = P.gradient(r);
    // Marquardt's damping (lambda H_ii), lambda / 10 on success (not below 1e-12), x 10 on failure, 30 tries.
    constexpr LmSchedule kSchedule{.down = 10, .min_lambda = 1e-12, .up = 10, .max_tries = 30, .diagonal_floor = 0};
    const bool improved = lm_iteration(H, g, lambda, kSchedule, [&](const Eigen::Vector2d& step) {
      const double C2 = C + step(0), k2 = k + step(1);
      if (!std::isfinite(C2) || !std::isfinite(k2) || k2 >= k_max) return LmStep::rejected;
      Eigen::VectorXd r2;
      P.residuals(C2, k2, r2);
      const double chi2_new = P.cost(r2);
      if (chi2_new > chi2) return LmStep::rejected;
      const double rel = (chi2 - chi2_new) / std::max(chi2, 1e-300);
      const bool small_step =
          std::fabs(step(0)) <= 1e-10 * (1 + std::fabs(C)) && std::fabs(step(1)) <= 1e-10 * (1 + std::fabs(k));
      C = C2;
      k = k2;
      r = r2;
      chi2 = chi2_new;
      if (rel < 1e-14 || small_step) converged = true;
      return LmStep::accepted;
    });
    if (!improved) converged = true;  // no downhill step left: at the minimum
  }
  if (!converged || !std::isfinite(C) || !std::isfinite(k))
    throw NumericalError("Beverloo fit: did not converge in " + std::to_string(o.max_iterations) + " iterations");

  // Covariance (J^T W J)^-1, scaled by the residual variance when unweighted.
  Eigen::Matrix2d cov = P.normal_matrix(C, k).inverse();
  fit.n_points = n;
  fit.n_widths = ps.widths.size();
  fit.dof = static_cast<int>(n) - 2;
  fit.chi2 = chi2;
  fit.reduced_chi2 = fit.dof > 0 ? chi2 / fit.dof : 0.0;
  fit.weighted = ps.all_sigma;
  if (!ps.all_sigma) cov *= fit.reduced_chi2;
  if (!(cov.allFinite())) throw NumericalError("Beverloo fit: singular covariance (are the widths too close?)");
  fit.C = C;
  fit.k = k;
  fit.C_stderr = std::sqrt(std::max(0.0, cov(0, 0)));
  fit.k_stderr = std::sqrt(std::max(0.0, cov(1, 1)));
  fit.corr_Ck = (fit.C_stderr > 0 && fit.k_stderr > 0) ? cov(0, 1) / (fit.C_stderr * fit.k_stderr) : 0.0;
  fit.residuals.assign(r.data(), r.data() + n);
  return fit;
}

BeverlooOptions beverloo_options_from_config(const Config& c) {
  BeverlooOptions o;
  o.diameter_mm = c.get_positive("flow.diameter_mm", o.diameter_mm);
  o.diameter_mm = c.get_positive("beverloo.diameter_mm", o.diameter_mm);
  o.phi_b = c.get_positive("beverloo.phi_b", o.phi_b);
  o.c_start = c.get_positive("beverloo.c_start", o.c_start);
  o.k_start = c.get_double("beverloo.k_start", o.k_start);
  return o;
}

nlohmann::json to_json(const BeverlooFit& f, const BeverlooOptions& o) {
  return {{"law", "Q [grains/s] = C (phi_b / a) sqrt(g) (W - k d)^(3/2), a = pi d^2 / 4"},
          {"C", f.C},
          {"C_stderr", f.C_stderr},
          {"k", f.k},
          {"k_stderr", f.k_stderr},
          {"corr_C_k", f.corr_Ck},
          {"k_d_mm", f.k * o.diameter_mm},
          {"chi2", f.chi2},
          {"dof", f.dof},
          {"reduced_chi2", f.reduced_chi2},
          {"weighted_by_stderr", f.weighted},
          {"n_points", f.n_points},
          {"n_widths", f.n_widths},
          {"iterations", f.iterations},
          {"diameter_mm", o.diameter_mm},
          {"phi_b", o.phi_b},
          {"g_mm_s2", units::g_mm_s2}};
}

}  // namespace ptv::flow
