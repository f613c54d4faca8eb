#pragma once
// Velocities from positions and time_s, never from a stored velocity column:
// footage gives only positions, so a simulation is compared with it only
// through velocities formed the same way from positions at the camera's rate
// (docs/analysis.md, "Noise/bias trade-off").
//
// A sample exists at point k of a track when the neighbours it needs (k-1 and
// k+1 for central differences, k-m..k+m for a Savitzky-Golay window of 2m+1)
// belong to the SAME track and every step between consecutive points is at
// most max_gap_frames frame intervals. Steps > 1 frame (a frame selection, a
// gap closed by linking memory, DEM sampling) are handled through time_s.
#include <cstdint>
#include <optional>
#include <vector>

#include "ptv/core/tables.hpp"

namespace ptv::analysis {

/// Local least-squares polynomial fit (Savitzky-Golay) over an odd window.
struct SavitzkyGolay {
  int window = 5;  ///< points, odd, >= 3
  int order = 2;   ///< polynomial order, 1 <= order < window
};

struct VelocityParams {
  /// Largest allowed time step between consecutive points of a track, in
  /// nominal frame intervals (Trajectories::frame_interval_s). Default 3: a gap
  /// of up to 2 missed frames (linking memory) is bridged, longer gaps end the
  /// stretch (the motion over them is not a velocity any more).
  double max_gap_frames = 3.0;
  /// Absent: central differences v_k = (x_{k+1} - x_{k-1}) / (t_{k+1} - t_{k-1}).
  std::optional<SavitzkyGolay> smoothing;
  /// Throws ConfigError naming the field on impossible values.
  void validate() const;
};

/// One velocity sample, at the position and time of the point it belongs to.
struct VelocitySample {
  std::int64_t frame = 0;
  double time_s = 0;    ///< s
  std::int64_t id = 0;
  double x_mm = 0, y_mm = 0;      ///< mm, physical frame (y down)
  double vx_mm_s = 0, vy_mm_s = 0;  ///< mm/s; vy > 0 is downward (gravity)
};

/// Velocity samples of every track, sorted by (frame, id). Validates `t`
/// (throws InputError on NaN positions, unsorted rows, ...).
std::vector<VelocitySample> compute_velocities(const Trajectories& t, const VelocityParams& p);

/// Noise gain G of the velocity estimator on uniform sampling: independent
/// position noise of standard deviation sigma (mm) per coordinate gives
/// velocity noise of variance G * sigma^2 / dt^2 (mm^2/s^2), which adds to
/// Tgx as a bias. Central differences: G = 1/2 (weights +-1/(2 dt)).
/// Savitzky-Golay: G = sum of the squared derivative weights (times dt^2),
/// e.g. 0.1 for window 5, order 2.
double velocity_noise_gain(const VelocityParams& p);

/// Derivative weights w_i (per unit time step) of the estimator at the centre
/// of a uniform window, v = sum_i w_i x_i / dt; i = -m..m.
std::vector<double> derivative_weights(const VelocityParams& p);

}  // namespace ptv::analysis
