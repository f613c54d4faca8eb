#include "ptv/analysis/region_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/analysis/order.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"

namespace ptv::analysis {
namespace {

nlohmann::json histogram_json(const Histogram& h) {
  nlohmann::json se = nlohmann::json::array();
  for (double v : h.density_stderr) se.push_back(json_or_null(v));
  return {{"edges_mm_s", h.edges_mm_s},
          {"density", h.density},
          {"density_stderr", se},
          {"counts", h.counts},
          {"n_outside_range", h.n_outside_range},
          {"density_unit", "s/mm"}};
}

// |psi6| of the grains in A, with the frame (index into s.frames) of each.
struct OrderInA {
  std::vector<double> abs_psi6;
  std::vector<std::size_t> frame_of;
  double neighbours_sum = 0;
};

// Per-frame packing fraction and psi6; frames in ascending order (points are sorted by frame).
OrderInA per_frame(const Trajectories& t, const StatsParams& p, RegionStats& s) {
  OrderInA order;
  std::vector<TrajectoryPoint> frame_points;
  for (std::size_t i = 0; i < t.points.size();) {
    std::size_t j = i;
    frame_points.clear();
    while (j < t.points.size() && t.points[j].frame == t.points[i].frame) frame_points.push_back(t.points[j++]);
    for (const auto& g : psi6_in_region(frame_points, p.region_mm, p.disk_diameter_mm)) {
      order.abs_psi6.push_back(std::abs(g.psi6));
      order.frame_of.push_back(s.frames.size());
      order.neighbours_sum += g.n_neighbours;
    }
    s.frames.push_back(t.points[i].frame);
    s.phi_per_frame.push_back(packing_fraction(frame_points, p.region_mm, p.disk_diameter_mm));
    i = j;
  }
  s.n_frames = static_cast<std::int64_t>(s.frames.size());
  return order;
}

// Region-A mean |psi6|, its block standard error and histogram.
void order_statistics(const OrderInA& o, std::size_t block_length, RegionStats& s) {
  const auto blocks = static_cast<std::size_t>(s.n_blocks);
  std::vector<double> sums(blocks, 0.0), counts(blocks, 0.0);
  std::vector<std::size_t> block_of;
  Welford w;
  for (std::size_t i = 0; i < o.abs_psi6.size(); ++i) {
    const std::size_t b = o.frame_of[i] / block_length;
    block_of.push_back(b);
    sums[b] += o.abs_psi6[i];
    counts[b] += 1.0;
    w.add(o.abs_psi6[i]);
  }
  s.n_psi6_grains = w.count();
  s.psi6_abs = w.mean();
  if (s.n_psi6_grains == 0) return;
  s.psi6_abs_stderr = block_standard_error(sums, counts);
  s.psi6_neighbours_mean = o.neighbours_sum / static_cast<double>(s.n_psi6_grains);
  s.psi6_hist = histogram(o.abs_psi6, 0.05, std::array<double, 2>{0.0, 1.0}, &block_of, blocks);
}

// The velocity samples inside region A, with the block of frames each belongs to.
struct SamplesInA {
  std::vector<double> vx, vy;
  std::vector<std::size_t> block_of;
};

SamplesInA samples_in_region(const std::vector<VelocitySample>& samples, std::size_t block_length, RegionStats& s) {
  SamplesInA a;
  std::int64_t foreign = 0;
  std::vector<char> frame_has_sample(s.frames.size(), 0);
  for (const auto& v : samples) {
    if (!s.region_mm.contains(v.x_mm, v.y_mm)) continue;
    const auto it = std::lower_bound(s.frames.begin(), s.frames.end(), v.frame);
    if (it == s.frames.end() || *it != v.frame) {
      ++foreign;
      continue;
    }
    if (!std::isfinite(v.vx_mm_s) || !std::isfinite(v.vy_mm_s))
      throw NumericalError(describe("region_stats", "non-finite velocity at frame " + std::to_string(v.frame) +
                                                        ", id " + std::to_string(v.id)));
    const auto fi = static_cast<std::size_t>(it - s.frames.begin());
    frame_has_sample[fi] = 1;
    a.vx.push_back(v.vx_mm_s);
    a.vy.push_back(v.vy_mm_s);
    a.block_of.push_back(fi / block_length);
  }
  if (foreign > 0)
    s.warnings.push_back(std::to_string(foreign) + " velocity samples at frames not in the table were ignored");
  s.n_samples = static_cast<std::int64_t>(a.vx.size());
  s.n_frames_with_samples = std::count(frame_has_sample.begin(), frame_has_sample.end(), 1);
  return a;
}

// Block standard error of a population variance: per-sample squared
// deviations from the global mean, summed per block of frames.
std::optional<double> variance_stderr(const std::vector<double>& v, const std::optional<double>& mean,
                                      const std::vector<std::size_t>& block_of, std::size_t n_blocks) {
  if (!mean || v.size() < 2) return std::nullopt;
  std::vector<double> sums(n_blocks, 0.0), counts(n_blocks, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double d = v[i] - *mean;
    sums[block_of[i]] += d * d;
    counts[block_of[i]] += 1.0;
  }
  return block_standard_error(sums, counts);
}

void temperatures(const SamplesInA& a, RegionStats& s) {
  Welford wx, wy;
  for (std::size_t i = 0; i < a.vx.size(); ++i) {
    wx.add(a.vx[i]);
    wy.add(a.vy[i]);
  }
  s.mean_vx_mm_s = wx.mean();
  s.mean_vy_mm_s = wy.mean();
  s.tgx_mm2_s2 = wx.variance_population();
  s.tgy_mm2_s2 = wy.variance_population();
  if (s.n_samples == 0) {
    s.warnings.push_back(s.n_velocity_samples_total == 0
                             ? "no velocity samples at all (tracks shorter than the velocity stencil?): "
                               "Tgx, Tgy and PDFs undefined"
                             : "no velocity samples inside region A: Tgx, Tgy and PDFs undefined");
  } else if (s.n_samples == 1) {
    s.warnings.push_back("a single velocity sample in region A: Tgx and Tgy undefined");
  }
  const auto blocks = static_cast<std::size_t>(s.n_blocks);
  s.tgx_stderr_mm2_s2 = variance_stderr(a.vx, s.mean_vx_mm_s, a.block_of, blocks);
  s.tgy_stderr_mm2_s2 = variance_stderr(a.vy, s.mean_vy_mm_s, a.block_of, blocks);
  if (s.tgx_mm2_s2 && !s.tgx_stderr_mm2_s2)
    s.warnings.push_back("samples in fewer than 2 blocks of frames: Tgx/Tgy standard errors undefined");
}

}  // namespace

double packing_fraction(const std::vector<TrajectoryPoint>& frame_points, const Rect& region,
                        std::optional<double> disk_diameter_mm) {
  if (!(region.area() > 0)) throw InputError(describe("packing_fraction", "region has zero area"));
  double area = 0;
  for (const auto& q : frame_points) {
    const double r = disk_diameter_mm ? 0.5 * *disk_diameter_mm : q.r_mm;
    if (!disk_diameter_mm && !(r > 0)) {
      throw InputError(describe("packing_fraction", "frame " + std::to_string(q.frame) + ", id " +
                                                        std::to_string(q.id) +
                                                        ": radius r_mm is 0 and no nominal disk diameter is set "
                                                        "(set stats.disk_radius = \"nominal\")"));
    }
    area += disk_rect_intersection_area(q.x_mm, q.y_mm, r, region);
  }
  return area / region.area();
}

Histogram histogram(const std::vector<double>& values, double bin, std::optional<std::array<double, 2>> range,
                    const std::vector<std::size_t>* block_of, std::size_t n_blocks) {
  require_positive(bin, "stats.pdf_bin_mm_s");
  Histogram h;
  if (values.empty() && !range) return h;
  double lo, hi;
  if (range) {
    lo = (*range)[0];
    hi = (*range)[1];
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi))
      throw ConfigError(describe("stats.pdf_range_mm_s",
                                 "needs lo < hi, got [" + format_exact(lo) + ", " + format_exact(hi) + "]"));
  } else {
    lo = *std::min_element(values.begin(), values.end());
    hi = *std::max_element(values.begin(), values.end());
  }
  // Bin k covers [(k - 1/2) bin, (k + 1/2) bin): bin 0 is centred on 0.
  const double kmin = std::floor(lo / bin + 0.5), kmax = std::floor(hi / bin + 0.5);
  const double nbins = kmax - kmin + 1;
  if (nbins > 1e6)
    throw ConfigError(describe("stats.pdf_bin_mm_s", "bin " + format_exact(bin) + " mm/s gives " + format_sig(nbins) +
                                                         " bins over [" + format_exact(lo) + ", " + format_exact(hi) +
                                                         "] mm/s"));
  const auto n = static_cast<std::size_t>(nbins);
  for (std::size_t i = 0; i <= n; ++i) h.edges_mm_s.push_back((kmin + static_cast<double>(i) - 0.5) * bin);
  h.counts.assign(n, 0);
  // Per block: in-range samples, and samples of each bin (for the standard errors).
  std::vector<double> in_block(n_blocks, 0.0), bin_block(block_of ? n * n_blocks : 0, 0.0);
  std::int64_t inside = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double k = std::floor(values[i] / bin + 0.5) - kmin;
    if (k < 0 || k >= nbins) {
      ++h.n_outside_range;
      continue;
    }
    const auto ki = static_cast<std::size_t>(k);
    ++h.counts[ki];
    ++inside;
    if (block_of) {
      in_block[(*block_of)[i]] += 1.0;
      bin_block[ki * n_blocks + (*block_of)[i]] += 1.0;
    }
  }
  if (inside == 0) return h;
  for (auto c : h.counts) h.density.push_back(static_cast<double>(c) / (static_cast<double>(inside) * bin));
  if (block_of) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::vector<double> sums(bin_block.begin() + static_cast<std::ptrdiff_t>(k * n_blocks),
                                     bin_block.begin() + static_cast<std::ptrdiff_t>((k + 1) * n_blocks));
      const auto se = block_standard_error(sums, in_block);
      h.density_stderr.push_back(se ? *se / bin : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return h;
}

RegionStats region_stats(const Trajectories& t, const StatsParams& p) {
  return region_stats(t, compute_velocities(t, p.velocity), p);
}

RegionStats region_stats(const Trajectories& t, const std::vector<VelocitySample>& samples, const StatsParams& p) {
  validate(t, "region_stats");
  p.validate();
  RegionStats s;
  s.region_mm = p.region_mm;
  s.velocity_noise_gain = velocity_noise_gain(p.velocity);
  s.frame_interval_s = t.frame_interval_s;
  s.n_velocity_samples_total = static_cast<std::int64_t>(samples.size());

  const OrderInA order = per_frame(t, p, s);
  const std::size_t F = s.frames.size();
  s.block_frames = p.block_frames ? *p.block_frames
                                  : static_cast<std::int64_t>(block_length_for(F, static_cast<std::size_t>(p.n_blocks)));
  const auto L = static_cast<std::size_t>(s.block_frames);
  s.n_blocks = static_cast<std::int64_t>(F == 0 ? 0 : (F + L - 1) / L);
  if (F == 0) {
    s.warnings.push_back("no frames: phi undefined");
  } else {
    Welford phi_acc;
    for (double v : s.phi_per_frame) phi_acc.add(v);
    s.phi = phi_acc.mean();
    s.phi_stderr = block_standard_error_series(s.phi_per_frame, L);
    if (!s.phi_stderr) s.warnings.push_back("fewer than 2 blocks of frames: phi_stderr undefined");
  }

  order_statistics(order, L, s);
  if (p.alternation) s.alternation = alternation(t, *p.alternation);

  const SamplesInA a = samples_in_region(samples, L, s);
  temperatures(a, s);
  const auto blocks = static_cast<std::size_t>(s.n_blocks);
  s.pdf_vx = histogram(a.vx, p.pdf_bin_mm_s, p.pdf_range_mm_s, &a.block_of, blocks);
  s.pdf_vy = histogram(a.vy, p.pdf_bin_mm_s, p.pdf_range_mm_s, &a.block_of, blocks);
  if (s.pdf_vx.n_outside_range + s.pdf_vy.n_outside_range > 0)
    s.warnings.push_back("some velocity samples lie outside stats.pdf_range_mm_s (densities use the samples inside)");
  return s;
}

nlohmann::json stats_json(const RegionStats& s, const StatsParams& p, const RunInfo& run) {
  nlohmann::json j = observables_json(s);
  j["n_samples"] = s.n_samples;
  j["n_frames"] = s.n_frames;
  j["n_frames_with_samples"] = s.n_frames_with_samples;
  j["n_velocity_samples_total"] = s.n_velocity_samples_total;
  j["region_mm"] = {{"x0", s.region_mm.x0}, {"x1", s.region_mm.x1}, {"y0", s.region_mm.y0}, {"y1", s.region_mm.y1}};
  j["pdf_vx"] = histogram_json(s.pdf_vx);
  j["pdf_vy"] = histogram_json(s.pdf_vy);
  j["alternation"] = s.alternation ? to_json(*s.alternation) : nlohmann::json(nullptr);
  j["n_psi6_grains"] = s.n_psi6_grains;
  j["psi6_neighbours_mean"] = json_or_null(s.psi6_neighbours_mean);
  j["psi6_hist"] = {{"edges", s.psi6_hist.edges_mm_s},
                    {"counts", s.psi6_hist.counts},
                    {"density", s.psi6_hist.density},
                    {"density_stderr", histogram_json(s.psi6_hist)["density_stderr"]}};
  nlohmann::json method;
  if (p.velocity.smoothing) {
    method["velocity"] = "savitzky_golay";
    method["sg_window"] = p.velocity.smoothing->window;
    method["sg_order"] = p.velocity.smoothing->order;
  } else {
    method["velocity"] = "central_difference";
  }
  method["max_gap_frames"] = p.velocity.max_gap_frames;
  method["frame_interval_s"] = s.frame_interval_s;
  method["velocity_noise_gain"] = s.velocity_noise_gain;
  // Tgx bias per unit position-noise variance: Tgx_bias = this * sigma_mm^2.
  method["tgx_bias_per_position_variance_s-2"] =
      s.frame_interval_s > 0 ? nlohmann::json(s.velocity_noise_gain / (s.frame_interval_s * s.frame_interval_s))
                             : nlohmann::json(nullptr);
  method["variance"] = "Welford (shifted), divide by N";
  method["stderr"] = "block averaging over consecutive frames (phi, Tgx, Tgy, PDF densities)";
  method["block_frames"] = s.block_frames;
  method["n_blocks"] = s.n_blocks;
  method["disk_diameter_mm"] = p.disk_diameter_mm ? nlohmann::json(*p.disk_diameter_mm) : nlohmann::json("measured r_mm");
  method["pdf_bin_mm_s"] = p.pdf_bin_mm_s;
  method["phi"] = "exact disk/rectangle intersection area, mean over frames";
  method["psi6"] = "(1/6) sum over the <= 6 nearest neighbours within 1.2 d of exp(6 i theta); |psi6| over grains "
                   "with centre in A, all frames";
  j["method"] = method;
  j["notes"] = p.notes;
  j["warnings"] = s.warnings;
  j["run"] = to_json(run);
  return j;
}

}  // namespace ptv::analysis
