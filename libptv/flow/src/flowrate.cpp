#include "ptv/flow/flowrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/units.hpp"
#include "ptv/core/order_stats.hpp"

namespace ptv::flow {

namespace {

struct Run {
  std::size_t a, b;  // sample indices, inclusive
  bool flowing;
};

// The samples of [t0, t1] that are not spikes, as arrays for fitting.
struct Window {
  std::vector<double> t, m;
};

class Analyser {
 public:
  Analyser(const MassSeries& s, const FlowOptions& o) : s_(s), o_(o) {}
  FlowResult run();

 private:
  Window window(double t0, double t1) const;
  std::optional<LineFit> fit(double t0, double t1, std::optional<double> tau = std::nullopt) const;
  double level(const Run& r) const;  // plateau level (median of its interior)
  std::optional<LineFit> steady_fit(double start, double end, double& ws, double& we) const;
  void local_slopes();
  void measure_drift(FlowResult& R, const std::vector<Run>& runs, std::optional<double> tau) const;
  // The steps of run(), in order.
  void sampling(FlowResult& R) const;
  void usable_length(FlowResult& R);
  void remove_spikes(FlowResult& R);
  std::vector<Run> flowing_or_stopped(FlowResult& R);
  FlowEpisode episode(const FlowResult& R, const std::vector<Run>& runs, std::size_t k) const;
  void clogs(FlowResult& R) const;
  void flow_rate(FlowResult& R, const std::vector<Run>& runs) const;

  const MassSeries& s_;
  const FlowOptions& o_;
  std::size_t n_ = 0;  // usable samples (before saturation)
  std::vector<double> clean_;           // mass with spikes replaced by the running median
  std::vector<unsigned char> spike_;
  std::vector<double> slope_;           // local slope, g/s (NaN: too few samples)
  double h_ = 0.25;                     // half state window, s
  LineFitOptions fit_options_;
};

Window Analyser::window(double t0, double t1) const {
  Window w;
  const auto& t = s_.time_s;
  auto lo = std::lower_bound(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n_), t0) - t.begin();
  for (auto i = static_cast<std::size_t>(lo); i < n_ && t[i] <= t1; ++i) {
    if (spike_[i]) continue;
    w.t.push_back(t[i]);
    w.m.push_back(s_.mass_g[i]);
  }
  return w;
}

std::optional<LineFit> Analyser::fit(double t0, double t1, std::optional<double> tau) const {
  auto w = window(t0, t1);
  if (w.t.size() < 5) return std::nullopt;
  auto fo = fit_options_;
  fo.integrated_autocorr = tau;
  return fit_line_robust(w.t, w.m, fo);
}

double Analyser::level(const Run& r) const {
  const auto& t = s_.time_s;
  std::vector<double> v;
  for (std::size_t i = r.a; i <= r.b; ++i)
    if (t[i] >= t[r.a] + h_ && t[i] <= t[r.b] - h_) v.push_back(clean_[i]);
  if (v.size() < 3)
    for (std::size_t i = r.a; i <= r.b; ++i) v.push_back(clean_[i]);
  return median(std::move(v));
}

void Analyser::local_slopes() {
  const auto& t = s_.time_s;
  std::vector<long double> S(n_ + 1, 0), St(n_ + 1, 0), Stt(n_ + 1, 0), Sm(n_ + 1, 0), Stm(n_ + 1, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    const long double x = t[i] - t[0], y = clean_[i];
    S[i + 1] = S[i] + 1;
    St[i + 1] = St[i] + x;
    Stt[i + 1] = Stt[i] + x * x;
    Sm[i + 1] = Sm[i] + y;
    Stm[i + 1] = Stm[i] + x * y;
  }
  slope_.assign(n_, std::nan(""));
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    while (t[lo] < t[i] - h_) ++lo;
    while (hi + 1 < n_ && t[hi + 1] <= t[i] + h_) ++hi;
    const long double c = S[hi + 1] - S[lo], st = St[hi + 1] - St[lo], stt = Stt[hi + 1] - Stt[lo];
    const long double sm = Sm[hi + 1] - Sm[lo], stm = Stm[hi + 1] - Stm[lo];
    const long double den = c * stt - st * st;
    if (c >= 3 && den > 0) slope_[i] = static_cast<double>((c * stm - st * sm) / den);
  }
}

std::optional<LineFit> Analyser::steady_fit(double start, double end, double& ws, double& we) const {
  ws = start + o_.transient_s;
  we = end - o_.end_trim_s;
  if (we - ws < o_.min_window_s) return std::nullopt;
  auto f = fit(ws, we);
  if (!f) return f;
  // Ringing that outlasts transient_s: start after the last stretch (in the
  // first half) whose 0.2 s residual RMS exceeds 3x the window's median.
  auto w = window(ws, we);
  const std::size_t n = w.t.size();
  std::vector<double> r2(n), env;
  for (std::size_t i = 0; i < n; ++i) r2[i] = std::pow(w.m[i] - f->at(w.t[i]), 2);
  std::vector<double> tenv;
  double acc = 0;
  std::size_t lo = 0;
  for (std::size_t i = 0; i < n; ++i) {
    acc += r2[i];
    while (w.t[lo] < w.t[i] - 0.2) acc -= r2[lo++];
    env.push_back(std::sqrt(std::max(0.0, acc) / static_cast<double>(i - lo + 1)));
    tenv.push_back(w.t[i]);
  }
  const double med = median(env);
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n && tenv[i] < 0.5 * (ws + we); ++i)
    if (med > 0 && env[i] > 3 * med) last = tenv[i];
  if (std::isfinite(last) && we - (last + 0.1) >= o_.min_window_s) {
    ws = last + 0.1;
    f = fit(ws, we);
  }
  return f;
}

// Plateaus are short (1-3 s) compared with the noise's correlation time
// scale, so their slope uncertainty uses the integrated autocorrelation time
// measured on the long steady window (same load cell), when there is one.
void Analyser::measure_drift(FlowResult& R, const std::vector<Run>& runs, std::optional<double> tau) const {
  const auto& t = s_.time_s;
  double wsum = 0, wsl = 0, plain = 0;
  int count = 0, exact = 0;
  for (const auto& r : runs) {
    if (r.flowing) continue;
    const double t0 = t[r.a] + h_, t1 = t[r.b] - h_;
    if (t1 - t0 < o_.drift_min_duration_s) continue;
    auto f = fit(t0, t1, tau);
    if (!f) continue;
    ++count;
    plain += f->slope_g_s;
    if (f->slope_stderr_g_s > 0) {
      const double w = 1.0 / (f->slope_stderr_g_s * f->slope_stderr_g_s);
      wsum += w;
      wsl += w * f->slope_g_s;
    } else {
      ++exact;
    }
  }
  if (count == 0) return;
  if (exact > 0 || wsum == 0) {  // noise-free plateaus
    R.drift_g_s = plain / count;
    R.drift_stderr_g_s = 0.0;
  } else {
    R.drift_g_s = wsl / wsum;
    R.drift_stderr_g_s = std::sqrt(1.0 / wsum);
  }
}

// Median step; gaps longer than gap_factor steps are reported (fits use the actual times).
void Analyser::sampling(FlowResult& R) const {
  const auto& t = s_.time_s;
  const std::size_t N = s_.size();
  std::vector<double> dts(N - 1);
  for (std::size_t i = 1; i < N; ++i) dts[i - 1] = t[i] - t[i - 1];
  R.sample_interval_s = median(dts);
  for (std::size_t i = 1; i < N; ++i)
    if (dts[i - 1] > o_.gap_factor * R.sample_interval_s) R.gaps_s.emplace_back(t[i - 1], t[i]);
  if (R.gaps_s.empty()) return;
  double longest = 0;
  for (const auto& g : R.gaps_s) longest = std::max(longest, g.second - g.first);
  R.notes.push_back(std::to_string(R.gaps_s.size()) + " gap(s) in time (longest " + format_sig(longest, 4) +
                    " s); fits use the actual times");
}

// Saturation: flagged samples, or a clipped top (>= 5 samples exactly at the
// maximum), ends the usable record (n_).
void Analyser::usable_length(FlowResult& R) {
  const auto& t = s_.time_s;
  const auto& m = s_.mass_g;
  const std::size_t N = s_.size();
  n_ = N;
  for (std::size_t i = 0; i < N; ++i)
    if (s_.saturated[i]) {
      n_ = i;
      break;
    }
  if (o_.detect_clipping && n_ == N) {
    const double top = *std::max_element(m.begin(), m.end());
    const auto at_top = std::count(m.begin(), m.end(), top);
    const double lowest = *std::min_element(m.begin(), m.end());
    if (at_top >= 5 && top > lowest) n_ = static_cast<std::size_t>(std::find(m.begin(), m.end(), top) - m.begin());
  }
  if (n_ < N) {
    R.saturated = true;
    R.saturation_time_s = t[n_];
    R.notes.push_back("load cell saturated from t = " + format_sig(t[n_], 4) + " s (" + format_sig(m[n_], 4) +
                      " g); later samples are not used");
  }
}

// Spikes against an 11-sample running median of the locally detrended
// series (a plain running median of a steep ramp is the sample itself).
void Analyser::remove_spikes(FlowResult& R) {
  const auto& t = s_.time_s;
  const auto& m = s_.mass_g;
  clean_.assign(m.begin(), m.begin() + static_cast<std::ptrdiff_t>(n_));
  spike_.assign(n_, 0);
  std::vector<double> med(n_), resid(n_), buf;
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t a = i >= 5 ? i - 5 : 0, b = std::min(n_ - 1, i + 5);
    buf.clear();
    for (std::size_t j = a; j < b; ++j) buf.push_back((m[j + 1] - m[j]) / (t[j + 1] - t[j]));
    const double slope = median(buf);
    buf.clear();
    for (std::size_t j = a; j <= b; ++j) buf.push_back(m[j] + slope * (t[i] - t[j]));
    med[i] = median(buf);
    resid[i] = m[i] - med[i];
  }
  R.noise_g = mad_sigma(resid);
  if (R.noise_g > 0)
    for (std::size_t i = 0; i < n_; ++i)
      if (std::fabs(resid[i]) > o_.spike_sigmas * R.noise_g) {
        spike_[i] = 1;
        clean_[i] = med[i];
        ++R.spikes;
      }
}

// Flowing and stopped stretches from the local slopes; short stops between
// flowing stretches are hesitations, not clogs. Empty (status and a note set)
// when the mass never rises: no flow, or a decreasing series.
std::vector<Run> Analyser::flowing_or_stopped(FlowResult& R) {
  const auto& t = s_.time_s;
  local_slopes();
  std::vector<double> finite, candidates;
  for (double v : slope_)
    if (std::isfinite(v)) {
      finite.push_back(v);
      if (v > 2 * o_.min_flow_g_s) candidates.push_back(v);
    }
  const auto min_candidates =
      std::max<std::size_t>(5, static_cast<std::size_t>(0.5 * o_.state_window_s / R.sample_interval_s));
  if (candidates.size() < min_candidates) {
    const double p10 = quantile(finite, 0.1);
    if (p10 < -2 * o_.min_flow_g_s) {
      R.status = "decreasing";
      R.notes.push_back("mass decreases (10th percentile of the local slope " + format_sig(p10, 4) +
                        " g/s): check the sign of the load-cell gain or the column");
    } else {
      R.status = "no_flow";
      R.notes.push_back("no flow: the mass never rises faster than " + format_sig(2 * o_.min_flow_g_s, 4) +
                        " g/s (the paper's 'no flow' outcome)");
    }
    return {};
  }
  const double q_ref = quantile(candidates, 0.9);
  const double threshold = std::max(o_.stop_fraction * q_ref, o_.min_flow_g_s);
  std::vector<Run> runs;
  bool state = false;
  for (std::size_t i = 0; i < n_; ++i) {
    if (std::isfinite(slope_[i])) state = slope_[i] > threshold;
    if (runs.empty() || runs.back().flowing != state) runs.push_back({i, i, state});
    else runs.back().b = i;
  }
  auto duration = [&](const Run& r) { return t[r.b] - t[r.a] + R.sample_interval_s; };
  for (std::size_t k = 1; k + 1 < runs.size(); ++k)
    if (!runs[k].flowing && duration(runs[k]) < o_.clog_min_duration_s) runs[k].flowing = true;
  std::vector<Run> merged;
  for (const auto& r : runs) {
    if (!merged.empty() && merged.back().flowing == r.flowing) merged.back().b = r.b;
    else merged.push_back(r);
  }
  return merged;
}

// One flowing stretch as an episode: onset and stop refined as the crossings
// of its fitted line with the plateau levels before and after it, the steady
// fit, and why it ended.
FlowEpisode Analyser::episode(const FlowResult& R, const std::vector<Run>& runs, std::size_t k) const {
  const auto& t = s_.time_s;
  const Run& r = runs[k];
  const Run* before = k > 0 ? &runs[k - 1] : nullptr;
  const Run* after = k + 1 < runs.size() ? &runs[k + 1] : nullptr;
  auto line = fit(t[r.a] + h_, t[r.b] - h_);
  if (!line) line = fit(t[r.a], t[r.b]);
  FlowEpisode e;
  auto cross = [&](const LineFit& f, double lvl, double lo, double hi) {
    if (!(f.slope_g_s > 0)) return std::clamp(0.5 * (lo + hi), lo, hi);
    return std::clamp(f.t_ref_s + (lvl - f.intercept_g) / f.slope_g_s, lo, hi);
  };
  const double lb = before ? level(*before) : 0, la = after ? level(*after) : 0;
  auto refine = [&](const LineFit& f) {
    e.start_s = before ? cross(f, lb, t[before->a], t[r.b]) : t[r.a];
    e.mass_start_g = before ? lb : f.at(t[r.a]);
    e.end_s = after ? cross(f, la, t[r.a], t[after->b]) : t[r.b];
    e.mass_end_g = after ? la : f.at(t[r.b]);
  };
  if (line) {
    refine(*line);
  } else {
    e.start_s = t[r.a];
    e.end_s = t[r.b];
    e.mass_start_g = before ? lb : clean_[r.a];
    e.mass_end_g = after ? la : clean_[r.b];
  }
  double ws = 0, we = 0;
  if (auto f = steady_fit(e.start_s, e.end_s, ws, we)) {
    e.fit = f;
    refine(*f);
  }
  if (!after) {
    e.end_reason = (R.saturated && r.b + 1 == n_) ? "saturation" : "end_of_series";
  } else if (k + 2 < runs.size()) {
    e.end_reason = "clog";
  } else if (o_.total_mass_g) {
    e.end_reason = e.mass_end_g - (R.episodes.empty() ? e.mass_start_g : R.episodes.front().mass_start_g) >=
                           (1 - o_.emptied_tolerance) * *o_.total_mass_g
                       ? "emptied"
                       : "clog";
  } else {
    e.end_reason = "final_stop";
  }
  return e;
}

// Clogs (episodes ended by a clog), the avalanches between two clogs, and
// whether the run clogged at all (unknown after a final stop without the silo's content).
void Analyser::clogs(FlowResult& R) const {
  const auto& t = s_.time_s;
  for (std::size_t k = 0; k < R.episodes.size(); ++k) {
    const auto& e = R.episodes[k];
    if (e.end_reason != "clog") continue;
    Clog c;
    c.time_s = e.end_s;
    c.mass_g = e.mass_end_g;
    if (k + 1 < R.episodes.size()) c.restart_s = R.episodes[k + 1].start_s;
    c.plateau_s = (c.restart_s ? *c.restart_s : t[n_ - 1]) - c.time_s;
    R.clogs.push_back(c);
    if (k > 0 && R.episodes[k - 1].end_reason == "clog") R.avalanches_g.push_back(e.mass_g());
  }
  const bool unknown_stop = !R.episodes.empty() && R.episodes.back().end_reason == "final_stop";
  if (!R.clogs.empty()) R.clogged = true;
  else if (!unknown_stop) R.clogged = false;
  if (unknown_stop)
    R.notes.push_back("flow stopped at t = " + format_sig(R.episodes.back().end_s, 4) + " s (" +
                      format_fixed(R.episodes.back().mass_g(), 1) +
                      " g in the last episode): clog or emptied silo? set flow.total_mass_g (" + option("total_mass_g") + ") to tell");
}

// Q from the longest fitted episode, corrected for the plateaus' drift.
void Analyser::flow_rate(FlowResult& R, const std::vector<Run>& runs) const {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < R.episodes.size(); ++k) {
    const auto& f = R.episodes[k].fit;
    if (f && (!best || f->t_end_s - f->t_start_s > R.episodes[*best].fit->t_end_s - R.episodes[*best].fit->t_start_s))
      best = k;
  }
  measure_drift(R, runs, best ? std::optional<double>(R.episodes[*best].fit->integrated_autocorr) : std::nullopt);
  if (!best) {
    double longest = 0;
    for (const auto& e : R.episodes) longest = std::max(longest, e.end_s - e.start_s);
    R.status = "too_short";
    R.notes.push_back("no steady window: longest flowing stretch " + format_sig(longest, 4) +
                      " s, need transient_s + min_window_s + end_trim_s = " +
                      format_sig(o_.transient_s + o_.min_window_s + o_.end_trim_s, 4) + " s");
    return;
  }
  R.main_episode = *best;
  const LineFit& f = *R.episodes[*best].fit;
  R.fit = f;
  R.window_start_s = f.t_start_s;
  R.window_end_s = f.t_end_s;
  R.q_raw_g_s = f.slope_g_s;
  double q = f.slope_g_s, var = f.slope_stderr_g_s * f.slope_stderr_g_s;
  if (o_.correct_drift && R.drift_g_s) {
    q -= *R.drift_g_s;
    var += *R.drift_stderr_g_s * *R.drift_stderr_g_s;
    R.drift_corrected = true;
  } else if (o_.correct_drift) {
    R.notes.push_back("zero drift not measured (no plateau of " + format_sig(o_.drift_min_duration_s, 4) +
                      " s); Q includes any drift of the load cell");
  }
  R.q_g_s = q;
  R.q_g_s_stderr = std::sqrt(var);
  R.q_grains_s = q / R.grain_mass_g;
  R.q_grains_s_stderr = *R.q_g_s_stderr / R.grain_mass_g;
}

FlowResult Analyser::run() {
  FlowResult R;
  R.source = s_.source;
  R.n_samples = s_.size();
  R.dropped_nan = s_.dropped_nan;
  R.grain_mass_g = units::sphere_mass_g(o_.diameter_mm, o_.density_kg_m3);
  h_ = o_.state_window_s / 2;
  fit_options_.huber_k = o_.huber_k;
  if (s_.dropped_nan > 0)
    R.notes.push_back(std::to_string(s_.dropped_nan) + " rows with NaN/empty values were skipped");
  const auto& t = s_.time_s;
  sampling(R);
  usable_length(R);
  if (n_ < 11 || t[n_ - 1] - t[0] < o_.state_window_s) {
    R.status = "too_short";
    R.notes.push_back("series too short to analyse: " + std::to_string(n_) + " usable samples over " +
                      format_sig(n_ ? t[n_ - 1] - t[0] : 0.0, 4) + " s");
    return R;
  }
  remove_spikes(R);
  const std::vector<Run> runs = flowing_or_stopped(R);
  if (runs.empty()) return R;  // no flow, or decreasing
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].flowing) R.episodes.push_back(episode(R, runs, k));
  if (!R.episodes.empty()) R.flow_start_s = R.episodes.front().start_s;
  clogs(R);
  flow_rate(R, runs);
  return R;
}

nlohmann::json fit_json(const LineFit& f) {
  return {{"t_ref_s", json_or_null(f.t_ref_s)},
          {"intercept_g", json_or_null(f.intercept_g)},
          {"slope_g_s", json_or_null(f.slope_g_s)},
          {"slope_stderr_g_s", json_or_null(f.slope_stderr_g_s)},
          {"slope_stderr_white_g_s", json_or_null(f.slope_stderr_white_g_s)},
          {"residual_scale_g", json_or_null(f.residual_scale_g)},
          {"residual_rms_g", json_or_null(f.residual_rms_g)},
          {"rho1", json_or_null(f.rho1)},
          {"integrated_autocorr_samples", json_or_null(f.integrated_autocorr)},
          {"ar_order", f.bandwidth},
          {"n", f.n},
          {"n_downweighted", f.n_downweighted},
          {"t_start_s", json_or_null(f.t_start_s)},
          {"t_end_s", json_or_null(f.t_end_s)}};
}

}  // namespace

FlowResult analyse_flow(const MassSeries& series, const FlowOptions& o) {
  require_positive(o.diameter_mm, "flow.diameter_mm");
  require_positive(o.density_kg_m3, "flow.density_kg_m3");
  require_positive(o.state_window_s, "flow.state_window_s");
  require_positive(o.stop_fraction, "flow.stop_fraction");
  if (o.stop_fraction >= 1) throw ConfigError(describe("flow.stop_fraction", "must be < 1, got " + format_exact(o.stop_fraction)));
  require_positive(o.min_flow_g_s, "flow.min_flow_g_s");
  require_positive(o.clog_min_duration_s, "flow.clog_min_duration_s");
  require_non_negative(o.transient_s, "flow.transient_s");
  require_non_negative(o.end_trim_s, "flow.end_trim_s");
  require_positive(o.min_window_s, "flow.min_window_s");
  require_positive(o.drift_min_duration_s, "flow.drift_min_duration_s");
  require_positive(o.huber_k, "flow.huber_k");
  require_positive(o.spike_sigmas, "flow.spike_sigmas");
  require_positive(o.gap_factor, "flow.gap_factor");
  if (o.total_mass_g) require_positive(*o.total_mass_g, "flow.total_mass_g");
  require_non_negative(o.emptied_tolerance, "flow.emptied_tolerance");
  if (series.size() < 2) throw InputError(describe(series.source, "fewer than 2 samples"));
  return Analyser(series, o).run();
}

FlowOptions flow_options_from_config(const Config& c) {
  FlowOptions o;
  auto d = [&](const char* key, double& v) { v = c.get_double(std::string("flow.") + key, v); };
  d("diameter_mm", o.diameter_mm);
  d("density_kg_m3", o.density_kg_m3);
  d("state_window_s", o.state_window_s);
  d("stop_fraction", o.stop_fraction);
  d("min_flow_g_s", o.min_flow_g_s);
  d("clog_min_duration_s", o.clog_min_duration_s);
  d("transient_s", o.transient_s);
  d("end_trim_s", o.end_trim_s);
  d("min_window_s", o.min_window_s);
  d("drift_min_duration_s", o.drift_min_duration_s);
  d("huber_k", o.huber_k);
  d("spike_sigmas", o.spike_sigmas);
  d("gap_factor", o.gap_factor);
  d("emptied_tolerance", o.emptied_tolerance);
  o.correct_drift = c.get_bool("flow.correct_drift", o.correct_drift);
  o.detect_clipping = c.get_bool("flow.detect_clipping", o.detect_clipping);
  if (auto v = c.get_double("flow.total_mass_g")) o.total_mass_g = *v;
  if (auto v = c.get_double("flow.total_grains")) {
    if (o.total_mass_g) throw ConfigError(describe(c.where("flow.total_grains"), "give total_mass_g or total_grains, not both"));
    o.total_mass_g = require_positive(*v, c.where("flow.total_grains")) * units::sphere_mass_g(o.diameter_mm, o.density_kg_m3);
  }
  return o;
}

const KnownKeys& known_keys() {
  static const KnownKeys keys = {
      "flow.diameter_mm", "flow.density_kg_m3", "flow.state_window_s", "flow.stop_fraction", "flow.min_flow_g_s",
      "flow.clog_min_duration_s", "flow.transient_s", "flow.end_trim_s", "flow.min_window_s",
      "flow.drift_min_duration_s", "flow.huber_k", "flow.spike_sigmas", "flow.gap_factor", "flow.emptied_tolerance",
      "flow.correct_drift", "flow.detect_clipping", "flow.total_mass_g", "flow.total_grains",
      "loadcell.time_column", "loadcell.mass_column", "loadcell.signal_column", "loadcell.offset", "loadcell.gain",
      "loadcell.saturation_raw", "loadcell.saturation_g",
      // synthetic_params_from_config (synthetic.hpp)
      "synthetic.sample_rate_hz", "synthetic.duration_s", "synthetic.flow_start_s", "synthetic.q_g_s",
      "synthetic.ramp_tau_s", "synthetic.total_mass_g", "synthetic.noise_g", "synthetic.ar1_noise_g",
      "synthetic.ar1_tau_s", "synthetic.ringing_g", "synthetic.ringing_hz", "synthetic.onset_ringing_g",
      "synthetic.onset_ringing_hz", "synthetic.onset_ringing_tau_s", "synthetic.drift_g_s", "synthetic.offset_g",
      "synthetic.saturation_g", "synthetic.spike_probability", "synthetic.spike_g", "synthetic.clog_times_s",
      "synthetic.restart_after_s",
      // beverloo_options_from_config (beverloo.hpp)
      "beverloo.diameter_mm", "beverloo.phi_b", "beverloo.c_start", "beverloo.k_start"};
  return keys;
}

nlohmann::json to_json(const FlowResult& R) {
  nlohmann::json j;
  j["status"] = R.status;
  j["source"] = R.source;
  j["q_g_s"] = json_or_null(R.q_g_s);
  j["q_g_s_stderr"] = json_or_null(R.q_g_s_stderr);
  j["q_grains_s"] = json_or_null(R.q_grains_s);
  j["q_grains_s_stderr"] = json_or_null(R.q_grains_s_stderr);
  j["window_start_s"] = json_or_null(R.window_start_s);
  j["window_end_s"] = json_or_null(R.window_end_s);
  j["clogged"] = json_or_null(R.clogged);
  nlohmann::json times = nlohmann::json::array(), clogs = nlohmann::json::array();
  for (const auto& c : R.clogs) {
    times.push_back(json_or_null(c.time_s));
    clogs.push_back({{"time_s", json_or_null(c.time_s)},
                     {"mass_g", json_or_null(c.mass_g)},
                     {"plateau_s", json_or_null(c.plateau_s)},
                     {"restart_s", json_or_null(c.restart_s)}});
  }
  j["clog_times_s"] = times;
  j["clogs"] = clogs;
  nlohmann::json av = nlohmann::json::array(), avn = nlohmann::json::array();
  for (double a : R.avalanches_g) {
    av.push_back(json_or_null(a));
    avn.push_back(json_or_null(a / R.grain_mass_g));
  }
  j["avalanches_g"] = av;
  j["avalanches_grains"] = avn;
  j["flow_start_s"] = json_or_null(R.flow_start_s);
  j["q_raw_g_s"] = json_or_null(R.q_raw_g_s);
  j["drift_g_s"] = json_or_null(R.drift_g_s);
  j["drift_stderr_g_s"] = json_or_null(R.drift_stderr_g_s);
  j["drift_corrected"] = R.drift_corrected;
  j["grain_mass_g"] = json_or_null(R.grain_mass_g);
  j["noise_g"] = json_or_null(R.noise_g);
  j["n_samples"] = R.n_samples;
  j["dropped_nan_rows"] = R.dropped_nan;
  j["spikes"] = R.spikes;
  j["sample_interval_s"] = json_or_null(R.sample_interval_s);
  j["saturated"] = R.saturated;
  j["saturation_time_s"] = json_or_null(R.saturation_time_s);
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : R.gaps_s) gaps.push_back({json_or_null(g.first), json_or_null(g.second)});
  j["gaps_s"] = gaps;
  nlohmann::json eps = nlohmann::json::array();
  for (const auto& e : R.episodes) {
    nlohmann::json je{{"start_s", json_or_null(e.start_s)},       {"end_s", json_or_null(e.end_s)},
                      {"mass_start_g", json_or_null(e.mass_start_g)}, {"mass_end_g", json_or_null(e.mass_end_g)},
                      {"mass_g", json_or_null(e.mass_g())},       {"end_reason", e.end_reason}};
    je["fit"] = e.fit ? fit_json(*e.fit) : nlohmann::json(nullptr);
    eps.push_back(je);
  }
  j["episodes"] = eps;
  j["fit"] = R.fit ? fit_json(*R.fit) : nlohmann::json(nullptr);
  j["notes"] = R.notes;
  j["uncertainty_method"] =
      "Huber slope; standard error inflated by tau = S(0)/var of the residual scores (Burg AR(p), AIC); "
      "plateau drift uncertainty (with the window's tau) added in quadrature";
  return j;
}

}  // namespace ptv::flow
