#include "ptv/analysis/velocity.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <numeric>
#include <sstream>

#include "ptv/core/error.hpp"

namespace ptv::analysis {
namespace {

// Least-squares polynomial derivative weights at tau = 0 for sample offsets
// tau (in frame intervals): row 1 of (A^T A)^-1 A^T with A_ij = tau_i^j.
Eigen::VectorXd sg_weights(const Eigen::VectorXd& tau, int order) {
  const Eigen::Index n = tau.size();
  Eigen::MatrixXd A(n, order + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    double v = 1.0;
    for (int j = 0; j <= order; ++j) {
      A(i, j) = v;
      v *= tau(i);
    }
  }
  // Solve A c = e_i for each unit vector at once via QR: c = pinv(A), row 1.
  const Eigen::MatrixXd pinv = A.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(n, n));
  return pinv.row(1).transpose();
}

}  // namespace

void VelocityParams::validate() const {
  if (!(max_gap_frames >= 1.0) || !std::isfinite(max_gap_frames)) {
    std::ostringstream s;
    s << "max_gap_frames must be >= 1 frame interval, got " << max_gap_frames;
    throw ConfigError(describe("stats.max_gap_frames", s.str()));
  }
  if (smoothing) {
    const auto& sg = *smoothing;
    if (sg.window < 3 || sg.window % 2 == 0) {
      throw ConfigError(describe("stats.sg_window", "Savitzky-Golay window must be odd and >= 3, got " +
                                                        std::to_string(sg.window)));
    }
    if (sg.order < 1 || sg.order >= sg.window) {
      throw ConfigError(describe("stats.sg_order", "Savitzky-Golay order must be in [1, window - 1], got " +
                                                       std::to_string(sg.order)));
    }
  }
}

std::vector<double> derivative_weights(const VelocityParams& p) {
  p.validate();
  if (!p.smoothing) return {-0.5, 0.0, 0.5};
  const int m = p.smoothing->window / 2;
  Eigen::VectorXd tau(2 * m + 1);
  for (int i = -m; i <= m; ++i) tau(i + m) = i;
  const Eigen::VectorXd w = sg_weights(tau, p.smoothing->order);
  return std::vector<double>(w.data(), w.data() + w.size());
}

double velocity_noise_gain(const VelocityParams& p) {
  const auto w = derivative_weights(p);
  double g = 0;
  for (double v : w) g += v * v;
  return g;
}

std::vector<VelocitySample> compute_velocities(const Trajectories& t, const VelocityParams& p) {
  validate(t, "compute_velocities");
  p.validate();
  const auto& pts = t.points;
  const double dt = t.frame_interval_s;
  // A step is allowed up to max_gap_frames intervals; the relative slack absorbs
  // rounding in recorded times (DEM: actual time of each record).
  const double max_step = p.max_gap_frames * dt * (1.0 + 1e-6);
  const int m = p.smoothing ? p.smoothing->window / 2 : 1;

  // Points ordered by (id, frame): each track is a contiguous run.
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return pts[a].id != pts[b].id ? pts[a].id < pts[b].id : pts[a].frame < pts[b].frame;
  });

  std::vector<VelocitySample> out;
  std::size_t begin = 0;
  while (begin < order.size()) {
    // A stretch: same id, every step <= max_step.
    std::size_t end = begin + 1;
    while (end < order.size() && pts[order[end]].id == pts[order[begin]].id &&
           pts[order[end]].time_s - pts[order[end - 1]].time_s <= max_step)
      ++end;
    const std::size_t len = end - begin;
    for (std::size_t k = begin + m; len >= static_cast<std::size_t>(2 * m + 1) && k + m < end; ++k) {
      const auto& c = pts[order[k]];
      VelocitySample s{c.frame, c.time_s, c.id, c.x_mm, c.y_mm, 0.0, 0.0};
      if (!p.smoothing) {
        const auto& a = pts[order[k - 1]];
        const auto& b = pts[order[k + 1]];
        const double span = b.time_s - a.time_s;
        s.vx_mm_s = (b.x_mm - a.x_mm) / span;
        s.vy_mm_s = (b.y_mm - a.y_mm) / span;
      } else {
        // Fit on the actual times (equal to classical SG on uniform sampling);
        // positions relative to the centre point keep the sums small.
        Eigen::VectorXd tau(2 * m + 1);
        for (int i = -m; i <= m; ++i) tau(i + m) = (pts[order[k + i]].time_s - c.time_s) / dt;
        const Eigen::VectorXd w = sg_weights(tau, p.smoothing->order);
        double vx = 0, vy = 0;
        for (int i = -m; i <= m; ++i) {
          const auto& q = pts[order[k + i]];
          vx += w(i + m) * (q.x_mm - c.x_mm);
          vy += w(i + m) * (q.y_mm - c.y_mm);
        }
        s.vx_mm_s = vx / dt;
        s.vy_mm_s = vy / dt;
      }
      out.push_back(s);
    }
    begin = end;
  }
  std::sort(out.begin(), out.end(), [](const VelocitySample& a, const VelocitySample& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
  });
  return out;
}

}  // namespace ptv::analysis
