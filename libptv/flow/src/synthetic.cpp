#include "ptv/flow/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"

namespace ptv::flow {

namespace {
// A flowing episode: the reading rises from `mass0` starting at `start`.
struct Episode {
  double start, end, mass0;
};

// Mass discharged by time dt after a (re)start with rate q and rise time tau.
double ramp_mass(double q, double tau, double dt) {
  if (dt <= 0) return 0;
  if (tau <= 0) return q * dt;
  return q * (dt - tau * (1 - std::exp(-dt / tau)));
}
void check_params(const SyntheticSeriesParams& p) {
  require_positive(p.sample_rate_hz, "synthetic.sample_rate_hz");
  require_positive(p.duration_s, "synthetic.duration_s");
  require_non_negative(p.q_g_s, "synthetic.q_g_s");
  require_non_negative(p.ramp_tau_s, "synthetic.ramp_tau_s");
  require_non_negative(p.total_mass_g, "synthetic.total_mass_g");
  for (std::size_t i = 0; i < p.clogs.size(); ++i) {
    if (p.clogs[i].time_s <= p.flow_start_s)
      throw ConfigError("synthetic.clogs[" + std::to_string(i) + "]: clog time must be after flow_start_s");
    if (i > 0 && p.clogs[i].time_s <= p.clogs[i - 1].time_s + std::max(0.0, p.clogs[i - 1].restart_after_s))
      throw ConfigError("synthetic.clogs[" + std::to_string(i) + "]: clogs must be sorted and after the previous restart");
  }
}

// Episodes of flow: from the start (and each restart) to the next clog, each
// rising from what the ones before discharged; the clog and restart times
// into `out`.
std::vector<Episode> flow_episodes(const SyntheticSeriesParams& p, SyntheticSeries& out) {
  std::vector<Episode> eps;
  double start = p.flow_start_s;
  for (const auto& c : p.clogs) {
    eps.push_back({start, c.time_s, 0});
    out.clog_times_s.push_back(c.time_s);
    if (c.restart_after_s < 0) {
      start = -1;
      break;
    }
    start = c.time_s + c.restart_after_s;
    out.restart_times_s.push_back(start);
  }
  if (start >= 0) eps.push_back({start, std::numeric_limits<double>::infinity(), 0});
  double mass = 0;
  for (auto& e : eps) {
    e.mass0 = mass;
    mass += ramp_mass(p.q_g_s, p.ramp_tau_s, std::min(e.end, 1e9) - e.start);
  }
  return eps;
}

// Clogs after the silo emptied did not happen: the episode that discharges
// total_mass_g ends then (out.empty_time_s); later episodes, clogs and
// restarts are dropped.
void end_when_empty(const SyntheticSeriesParams& p, std::vector<Episode>& eps, SyntheticSeries& out) {
  if (!(p.total_mass_g > 0)) return;
  for (std::size_t k = 0; k < eps.size(); ++k) {
    const double end_mass = eps[k].mass0 + ramp_mass(p.q_g_s, p.ramp_tau_s, std::min(eps[k].end, 1e9) - eps[k].start);
    if (!(end_mass >= p.total_mass_g)) continue;
    // Solve ramp_mass(dt) = total - mass0 by bisection (monotonic).
    double lo = 0, hi = std::min(eps[k].end, 1e9) - eps[k].start;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (eps[k].mass0 + ramp_mass(p.q_g_s, p.ramp_tau_s, mid) < p.total_mass_g ? lo : hi) = mid;
    }
    out.empty_time_s = eps[k].start + hi;
    eps[k].end = out.empty_time_s;
    eps.resize(k + 1);
    while (!out.clog_times_s.empty() && out.clog_times_s.back() >= out.empty_time_s) out.clog_times_s.pop_back();
    while (!out.restart_times_s.empty() && out.restart_times_s.back() >= out.empty_time_s)
      out.restart_times_s.pop_back();
    return;
  }
}

// The mass discharged by time t (s), g: at most total_mass_g when it is set.
double true_mass(const SyntheticSeriesParams& p, const std::vector<Episode>& eps, double t) {
  double m = 0;
  for (const auto& e : eps) {
    if (t < e.start) break;
    m = e.mass0 + ramp_mass(p.q_g_s, p.ramp_tau_s, std::min(t, e.end) - e.start);
  }
  if (p.total_mass_g > 0) m = std::min(m, p.total_mass_g);
  return m;
}

// The readings (out.series, out.true_mass_g): the true mass plus offset,
// drift, white and AR(1) noise, steady ringing and ringing excited at each
// onset, spikes; clipped at saturation_g.
void sample_readings(const SyntheticSeriesParams& p, const std::vector<Episode>& eps, std::uint64_t seed,
                     SyntheticSeries& out) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double dt = 1.0 / p.sample_rate_hz;
  const auto n = static_cast<std::size_t>(std::floor(p.duration_s * p.sample_rate_hz)) + 1;
  const double phi = p.ar1_tau_s > 0 ? std::exp(-dt / p.ar1_tau_s) : 0.0;
  double ar = p.ar1_noise_g * gauss(rng);  // stationary start
  const double phase = 2 * units::pi * uni(rng);
  std::vector<double> t(n), m(n);
  out.true_mass_g.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i) * dt;
    const double truth = true_mass(p, eps, t[i]);
    out.true_mass_g[i] = truth;
    ar = phi * ar + std::sqrt(1 - phi * phi) * p.ar1_noise_g * gauss(rng);
    double v = p.offset_g + truth + p.drift_g_s * t[i] + p.noise_g * gauss(rng) + ar +
               p.ringing_g * std::sin(2 * units::pi * p.ringing_hz * t[i] + phase);
    for (const auto& e : eps) {  // damped ringing excited at each onset
      const double s = t[i] - e.start;
      if (s >= 0 && s < 10 * p.onset_ringing_tau_s && p.onset_ringing_tau_s > 0)
        v += p.onset_ringing_g * std::exp(-s / p.onset_ringing_tau_s) * std::sin(2 * units::pi * p.onset_ringing_hz * s);
    }
    if (p.spike_probability > 0 && uni(rng) < p.spike_probability) v += (uni(rng) < 0.5 ? -1 : 1) * p.spike_g;
    m[i] = std::min(v, p.saturation_g);
  }
  std::optional<double> sat;
  if (std::isfinite(p.saturation_g)) sat = p.saturation_g;
  out.series = make_series(std::move(t), std::move(m), "synthetic", sat);
}

}  // namespace

SyntheticSeries synthetic_series(const SyntheticSeriesParams& p, std::uint64_t seed) {
  check_params(p);
  SyntheticSeries out;
  std::vector<Episode> eps = flow_episodes(p, out);
  end_when_empty(p, eps, out);
  sample_readings(p, eps, seed, out);
  return out;
}

SyntheticSeriesParams synthetic_params_from_config(const Config& c) {
  SyntheticSeriesParams p;
  auto d = [&](const char* key, double& v) { v = c.get_double(std::string("synthetic.") + key, v); };
  d("sample_rate_hz", p.sample_rate_hz);
  d("duration_s", p.duration_s);
  d("flow_start_s", p.flow_start_s);
  d("q_g_s", p.q_g_s);
  d("ramp_tau_s", p.ramp_tau_s);
  d("total_mass_g", p.total_mass_g);
  d("noise_g", p.noise_g);
  d("ar1_noise_g", p.ar1_noise_g);
  d("ar1_tau_s", p.ar1_tau_s);
  d("ringing_g", p.ringing_g);
  d("ringing_hz", p.ringing_hz);
  d("onset_ringing_g", p.onset_ringing_g);
  d("onset_ringing_hz", p.onset_ringing_hz);
  d("onset_ringing_tau_s", p.onset_ringing_tau_s);
  d("drift_g_s", p.drift_g_s);
  d("offset_g", p.offset_g);
  d("saturation_g", p.saturation_g);
  d("spike_probability", p.spike_probability);
  d("spike_g", p.spike_g);
  const auto times = c.get_doubles("synthetic.clog_times_s").value_or(std::vector<double>{});
  const auto restarts = c.get_doubles("synthetic.restart_after_s").value_or(std::vector<double>(times.size(), -1.0));
  if (restarts.size() != times.size())
    throw ConfigError(describe(c.where("synthetic.restart_after_s"),
                               "must have as many entries as synthetic.clog_times_s (" + std::to_string(times.size()) + ")"));
  for (std::size_t i = 0; i < times.size(); ++i) p.clogs.push_back({times[i], restarts[i]});
  return p;
}

}  // namespace ptv::flow
