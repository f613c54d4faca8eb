#include "ptv/analysis/alternation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"

namespace ptv::analysis {
namespace {

struct Crossing {
  double time_s = 0;
  bool left = false;
};

// Downward crossings of the line by each track, in time order.
std::vector<Crossing> crossings(const Trajectories& t, const AlternationParams& p) {
  std::vector<std::size_t> order(t.points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& pa = t.points[a];
    const auto& pb = t.points[b];
    return pa.id != pb.id ? pa.id < pb.id : pa.frame < pb.frame;
  });
  const double max_gap_s = p.max_gap_frames * t.frame_interval_s * (1 + 1e-9);
  std::vector<Crossing> out;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const auto& a = t.points[order[i - 1]];
    const auto& b = t.points[order[i]];
    if (a.id != b.id || b.time_s - a.time_s > max_gap_s) continue;
    if (!(a.y_mm < p.line_y_mm && b.y_mm >= p.line_y_mm)) continue;
    const double f = (p.line_y_mm - a.y_mm) / (b.y_mm - a.y_mm);
    const double x = a.x_mm + f * (b.x_mm - a.x_mm);
    out.push_back({a.time_s + f * (b.time_s - a.time_s), x < 0});
  }
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.time_s < b.time_s; });
  return out;
}

// Side changes of a share series under the hysteresis rule; with `at`, the bins that make them.
int count_switches(const std::vector<double>& share, double hysteresis, std::vector<std::size_t>* at = nullptr,
                   std::vector<int>* to_left = nullptr) {
  const double hi = 0.5 + hysteresis, lo = 0.5 - hysteresis;
  int side = 0, n = 0;  // side: 0 unknown, 1 left, -1 right
  for (std::size_t k = 0; k < share.size(); ++k) {
    const double s = share[k];
    if (std::isnan(s)) continue;
    const int now = s > hi ? 1 : s < lo ? -1 : side;
    if (side != 0 && now != side) {
      ++n;
      if (at) at->push_back(k);
      if (to_left) to_left->push_back(now == 1);
    }
    side = now;
  }
  return n;
}

// Switches, dwell times between them, and the null model's switch count.
void switches(Alternation& a) {
  std::vector<std::size_t> at;
  count_switches(a.share_left, a.params.hysteresis, &at, &a.switch_to_left);
  for (std::size_t k : at) a.switch_times_s.push_back(a.bin_start_s[k] + 0.5 * a.params.bin_s);
  Welford w;
  for (std::size_t k = 1; k < a.switch_times_s.size(); ++k) {
    a.dwell_s.push_back(a.switch_times_s[k] - a.switch_times_s[k - 1]);
    w.add(a.dwell_s.back());
  }
  a.dwell_mean_s = w.mean();
  if (const auto v = w.variance_population(); v && w.count() >= 2)
    a.dwell_stderr_s = std::sqrt(*v * static_cast<double>(w.count()) / static_cast<double>(w.count() - 1) /
                                 static_cast<double>(w.count()));
  const double q = static_cast<double>(a.n_left) / static_cast<double>(a.n_left + a.n_right);
  std::mt19937_64 rng(1);
  Welford null;
  std::vector<double> share(a.share_left.size());
  for (int r = 0; r < kNullReplicas; ++r) {
    for (std::size_t k = 0; k < share.size(); ++k) {
      const auto n = a.left[k] + a.right[k];
      share[k] = n > 0 ? static_cast<double>(std::binomial_distribution<std::int64_t>(n, q)(rng)) / static_cast<double>(n)
                       : std::numeric_limits<double>::quiet_NaN();
    }
    null.add(count_switches(share, a.params.hysteresis));
  }
  a.null_switches_mean = null.mean();
  if (const auto v = null.variance_population()) {
    a.null_switches_sd = std::sqrt(*v);
    if (*a.null_switches_sd > 0)
      a.switches_z = (static_cast<double>(a.switch_times_s.size()) - *a.null_switches_mean) / *a.null_switches_sd;
  }
}

}  // namespace

void AlternationParams::validate() const {
  if (!std::isfinite(line_y_mm))
    throw ConfigError(describe("stats.alternation_line_y_mm", "must be finite, got " + format_exact(line_y_mm)));
  require_positive(bin_s, "stats.alternation_bin_s");
  if (!(hysteresis >= 0 && hysteresis < 0.5))
    throw ConfigError(describe("stats.alternation_hysteresis", "must be in [0, 0.5), got " + format_exact(hysteresis)));
  require_positive(max_gap_frames, "stats.max_gap_frames");
}

Alternation alternation(const Trajectories& t, const AlternationParams& p) {
  p.validate();
  Alternation a;
  a.params = p;
  const auto c = crossings(t, p);
  if (c.empty()) return a;
  // Bins from the first frame's time, so the series starts with the data.
  double t0 = c.front().time_s;
  for (const auto& q : t.points) t0 = std::min(t0, q.time_s);
  const auto n_bins = static_cast<std::size_t>(std::floor((c.back().time_s - t0) / p.bin_s)) + 1;
  if (n_bins > 10'000'000)
    throw ConfigError(describe("stats.alternation_bin_s", format_exact(p.bin_s) + " s gives too many bins"));
  a.left.assign(n_bins, 0);
  a.right.assign(n_bins, 0);
  for (const auto& q : c) {
    const auto k = std::min(n_bins - 1, static_cast<std::size_t>(std::floor((q.time_s - t0) / p.bin_s)));
    (q.left ? a.left : a.right)[k] += 1;
    (q.left ? a.n_left : a.n_right) += 1;
  }
  for (std::size_t k = 0; k < n_bins; ++k) {
    a.bin_start_s.push_back(t0 + static_cast<double>(k) * p.bin_s);
    const auto n = a.left[k] + a.right[k];
    a.share_left.push_back(n > 0 ? static_cast<double>(a.left[k]) / static_cast<double>(n)
                                 : std::numeric_limits<double>::quiet_NaN());
  }
  switches(a);
  return a;
}

nlohmann::json to_json(const Alternation& a) {
  nlohmann::json share = nlohmann::json::array();
  for (double s : a.share_left) share.push_back(json_or_null(s));
  return {{"line_y_mm", a.params.line_y_mm},
          {"bin_s", a.params.bin_s},
          {"hysteresis", a.params.hysteresis},
          {"n_left", a.n_left},
          {"n_right", a.n_right},
          {"bin_start_s", a.bin_start_s},
          {"left", a.left},
          {"right", a.right},
          {"share_left", share},
          {"switch_times_s", a.switch_times_s},
          {"switch_to_left", a.switch_to_left},
          {"n_switches", a.switch_times_s.size()},
          {"dwell_s", a.dwell_s},
          {"dwell_mean_s", json_or_null(a.dwell_mean_s)},
          {"dwell_stderr_s", json_or_null(a.dwell_stderr_s)},
          {"null_switches_mean", json_or_null(a.null_switches_mean)},
          {"null_switches_sd", json_or_null(a.null_switches_sd)},
          {"switches_z", json_or_null(a.switches_z)},
          {"null_model", "each crossing left with the run's overall left share, independently, same bins and rule; " +
                             std::to_string(kNullReplicas) + " replicas, seed 1"},
          {"rule", "downward crossings of y = line_y_mm; left x < 0; side changes when the left share in a bin passes "
                   "1/2 +- hysteresis; dwell = time between consecutive switches"}};
}

}  // namespace ptv::analysis
