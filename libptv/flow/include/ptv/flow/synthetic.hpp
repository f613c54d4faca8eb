#pragma once
// Synthetic load-cell series with a known flow rate, for tests, coverage
// checks and sample data. Every disturbance a real series has is a parameter:
// white and AR(1)-correlated noise, persistent ringing, a damped ringing burst
// at each flow onset, a linear drift, the opening ramp, clogs with optional
// restarts, an emptying silo, saturation and spikes.
//
// The noise-free reading is m(t) = (mass that has left the exit): for a
// falling stream, impact force plus landed mass equals that (the classic
// hourglass-on-a-scale result), so a clog shows as an abrupt stop.
#include <cstdint>
#include <limits>
#include <vector>

#include "ptv/core/config.hpp"
#include "ptv/flow/mass_series.hpp"

namespace ptv::flow {

struct SyntheticClog {
  double time_s = 10.0;          ///< s, when the reading stops increasing
  double restart_after_s = -1.0;  ///< s of plateau before flow restarts; < 0: never restarts
};

struct SyntheticSeriesParams {
  double sample_rate_hz = 100.0;   ///< load-cell sampling rate, samples/s
  double duration_s = 30.0;        ///< s, length of the record (starts at t = 0)
  double flow_start_s = 1.0;       ///< s, when the reading starts increasing (gate opening + fall time)
  double q_g_s = 100.0;            ///< g/s, steady flow rate (the truth)
  double ramp_tau_s = 0.15;        ///< s, flow-rate rise time after each (re)start
  double total_mass_g = 0.0;       ///< g in the silo; the flow stops when all of it is out (0: unlimited)
  std::vector<SyntheticClog> clogs;  ///< sorted by time
  double noise_g = 0.1;            ///< g, white Gaussian noise standard deviation
  double ar1_noise_g = 0.1;        ///< g, stationary s.d. of the AR(1) noise
  double ar1_tau_s = 0.1;          ///< s, AR(1) correlation time
  double ringing_g = 0.2;          ///< g, amplitude of the persistent ringing (random phase)
  double ringing_hz = 12.0;        ///< Hz
  double onset_ringing_g = 3.0;    ///< g, amplitude of the damped ringing at each flow onset
  double onset_ringing_hz = 8.0;   ///< Hz
  double onset_ringing_tau_s = 0.3;  ///< s, its decay time
  double drift_g_s = 0.02;         ///< g/s, linear drift of the zero
  double offset_g = 0.0;           ///< g, reading at t = 0 with nothing discharged
  double saturation_g = std::numeric_limits<double>::infinity();  ///< g, readings clipped here
  double spike_probability = 0.0;  ///< per sample, probability of a spike
  double spike_g = 20.0;           ///< g, spike height (random sign)
};

struct SyntheticSeries {
  MassSeries series;                 ///< what the load cell reports
  std::vector<double> true_mass_g;   ///< noise-free discharged mass at each sample
  std::vector<double> clog_times_s;  ///< s, when each clog stopped the reading (emptying excluded)
  std::vector<double> restart_times_s;  ///< s
  double empty_time_s = -1;          ///< s, when the silo emptied (-1: did not)
};

/// Deterministic for a given seed (std::mt19937_64). Throws ConfigError on
/// impossible parameters (non-positive rate or duration, unsorted clogs).
SyntheticSeries synthetic_series(const SyntheticSeriesParams& params, std::uint64_t seed);

/// [synthetic] keys with the names of the fields above; clogs as arrays
/// clog_times_s = [...] and restart_after_s = [...] (same length).
SyntheticSeriesParams synthetic_params_from_config(const Config& config);

}  // namespace ptv::flow
