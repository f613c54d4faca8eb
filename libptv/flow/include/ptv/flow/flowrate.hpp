#pragma once
// Flow rate, flowing episodes and clogs from one load-cell series.
//
// Method (docs/flow.md has the formulas and measured coverage):
//  1. Spikes are found against an 11-sample running median (> spike_sigmas
//     robust sigmas) and ignored by the state detector.
//  2. A local least-squares slope over state_window_s classifies each sample
//     as flowing or stopped: stopped when the slope is below
//     max(stop_fraction * Q_ref, min_flow_g_s), Q_ref being the 90th
//     percentile of the local slopes (the flowing rate).
//  3. Stops shorter than clog_min_duration_s between two flowing stretches
//     are merged into the flow. Each flowing episode's start/end is refined
//     as the crossing of its fitted line with the plateau level before/after.
//  4. The steady window of the longest episode skips transient_s after its
//     start (extended while the residual envelope is still ringing) and
//     end_trim_s before its end; Q is the robust (Huber) slope there, with a
//     standard error for correlated residuals (see robust_fit.hpp).
//  5. A linear zero drift, measured on the plateaus (stopped stretches of at
//     least drift_min_duration_s), is subtracted from Q and its uncertainty
//     added in quadrature.
// Data-quality outcomes (no flow, too short, decreasing mass, saturation) are
// results with status and notes, never NaN numbers.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/config.hpp"
#include "ptv/core/units.hpp"
#include "ptv/flow/robust_fit.hpp"
#include "ptv/flow/mass_series.hpp"

namespace ptv::flow {

struct FlowOptions {
  double diameter_mm = units::paper_diameter_mm;          ///< mm, grain diameter (grain mass from it)
  double density_kg_m3 = 8000.0;      ///< kg/m^3, grain density (stainless steel)
  double state_window_s = 0.5;        ///< s, window of the local slope used to tell flowing from stopped
  double stop_fraction = 0.25;        ///< stopped if local slope < this fraction of the flowing rate ...
  double min_flow_g_s = 1.0;          ///< g/s ... or below this floor (noise and drift allowance)
  double clog_min_duration_s = 1.0;   ///< s, a plateau must last this long to count as a clog
  double transient_s = 1.0;           ///< s skipped after each flow onset (opening ramp, ringing)
  double end_trim_s = 0.5;            ///< s dropped before each flow end (deceleration)
  double min_window_s = 1.0;          ///< s, shortest steady window that is fitted
  double drift_min_duration_s = 1.0;  ///< s, shortest plateau used to measure drift
  bool correct_drift = true;          ///< subtract the plateau drift from Q
  double huber_k = 1.345;             ///< Huber constant (robust residual scales)
  double spike_sigmas = 8.0;          ///< spike threshold, robust sigmas from the running median
  double gap_factor = 3.0;            ///< a time step > gap_factor * median step is a gap
  std::optional<double> total_mass_g;  ///< g in the silo; tells an emptied silo from a final clog
  double emptied_tolerance = 0.05;    ///< final stop within this fraction of total_mass_g = emptied
  bool detect_clipping = true;        ///< >= 5 samples exactly at the series maximum = saturated
};

struct FlowEpisode {
  double start_s = 0, end_s = 0;          ///< s, refined onset and stop
  double mass_start_g = 0, mass_end_g = 0;  ///< g, plateau levels before/after (or first/last reading)
  /// "clog" (plateau, restart or final), "emptied", "end_of_series",
  /// "final_stop" (clog or emptied: total mass unknown), "saturation".
  std::string end_reason;
  std::optional<LineFit> fit;             ///< steady-window fit, if long enough
  double mass_g() const { return mass_end_g - mass_start_g; }
};

struct Clog {
  double time_s = 0;                 ///< s, when the reading stopped increasing
  double mass_g = 0;                 ///< g, plateau level
  double plateau_s = 0;              ///< s, how long the plateau lasted in the record
  std::optional<double> restart_s;   ///< s, when flow resumed (if it did)
};

struct FlowResult {
  /// "ok", "no_flow", "too_short" (no steady window long enough), "decreasing".
  std::string status = "ok";
  std::vector<std::string> notes;   ///< human-readable diagnostics
  std::string source;
  std::size_t n_samples = 0, dropped_nan = 0, spikes = 0;
  double sample_interval_s = 0;     ///< s, median time step
  double noise_g = 0;               ///< g, robust noise level about the running median
  double grain_mass_g = 0;          ///< g, from diameter and density
  std::optional<double> q_g_s, q_g_s_stderr, q_grains_s, q_grains_s_stderr;
  std::optional<double> q_raw_g_s;  ///< g/s, fitted slope before drift correction
  std::optional<double> window_start_s, window_end_s;
  std::optional<LineFit> fit;       ///< the steady-window fit (main episode)
  std::optional<double> drift_g_s, drift_stderr_g_s;  ///< zero drift measured on plateaus
  bool drift_corrected = false;
  std::optional<double> flow_start_s;
  std::optional<bool> clogged;      ///< null when the final stop cannot be classified
  std::vector<Clog> clogs;
  std::vector<double> avalanches_g;  ///< mass discharged between a restart and the next clog
  std::vector<FlowEpisode> episodes;
  bool saturated = false;
  std::optional<double> saturation_time_s;
  std::vector<std::pair<double, double>> gaps_s;  ///< (from, to) s
  std::size_t main_episode = 0;     ///< index in episodes of the fitted one (if any)
};

/// Analyses one series. Throws ConfigError for impossible options; data
/// problems are reported in the result (status, notes).
FlowResult analyse_flow(const MassSeries& series, const FlowOptions& options = {});

/// [flow] keys named like the FlowOptions fields.
FlowOptions flow_options_from_config(const Config& config);
/// Every key of a flow config: [flow], [loadcell], [synthetic], [beverloo], for
/// Config::reject_unknown_keys.
const KnownKeys& known_keys();

/// JSON with q_g_s, q_g_s_stderr, q_grains_s, window_start_s, window_end_s,
/// clogged, clog_times_s, ... ; absent values are null.
nlohmann::json to_json(const FlowResult& result);

}  // namespace ptv::flow
