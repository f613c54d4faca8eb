#pragma once
// Small builders of Trajectories for the analysis tests.
#include <cmath>
#include <functional>

#include "ptv/core/tables.hpp"

namespace ptv::test {

/// Tracks id = 0..n-1 over frames 0..nf-1 at interval dt; position(id, t) gives (x, y) mm.
inline Trajectories make_tracks(int n, int nf, double dt,
                                const std::function<std::pair<double, double>(int, double)>& position,
                                double r_mm = 3.175) {
  Trajectories t;
  t.frame_interval_s = dt;
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < n; ++i) {
      const double time = f * dt;
      const auto [x, y] = position(i, time);
      t.points.push_back({f, time, i, x, y, r_mm});
    }
  return t;
}

}  // namespace ptv::test
