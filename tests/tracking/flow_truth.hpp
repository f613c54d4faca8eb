#pragma once
// A simple ground-truth flow for linking tests, independent of the synth module:
// a jittered hexagonal packing advected by a smooth convergent downward field
// (fastest on the axis) plus per-particle Ornstein-Uhlenbeck velocity
// fluctuations, |v| capped at the maximum speed. The lattice extends above the
// frame so particles enter at the top; points outside the frame are not
// reported (the particle is out of view). Overlaps are not prevented: the
// relative drift of neighbours over 50 frames is a few px against a ~26 px
// spacing, which is harder for a linker than real non-overlapping grains.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <tuple>
#include <vector>

#include "ptv/core/tables.hpp"
#include "ptv/core/units.hpp"

namespace ptv::test {

inline PixelTracks simple_flow_truth(int width, int height, double r_px, double phi, int n_frames,
                                     double max_speed, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> jitter(-1, 1);
  // Hexagonal spacing a for area fraction phi: phi = pi r^2 / (sqrt(3)/2 a^2).
  const double a = r_px * std::sqrt(2 * ptv::units::pi / (std::sqrt(3.0) * phi));
  const double row = a * std::sqrt(3.0) / 2;
  const double top = -(n_frames * max_speed + 2 * a);
  struct P {
    double x, y, ux = 0, uy = 0;
  };
  std::vector<P> ps;
  int j = 0;
  for (double y = top; y < height + a; y += row, ++j)
    for (double x = -a + (j % 2) * a / 2; x < width + a; x += a) ps.push_back({x + jitter(rng), y + jitter(rng)});
  const double xc = width / 2.0, sigma_u = 0.3 * max_speed / 4, rho = 0.6;
  PixelTracks out;
  for (int f = 0; f < n_frames; ++f) {
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps[i].x >= 0 && ps[i].x <= width - 1 && ps[i].y >= 0 && ps[i].y <= height - 1)
        out.push_back({f, static_cast<std::int64_t>(i), ps[i].x, ps[i].y, r_px, 1.0});
    for (P& p : ps) {
      const double s = (p.x - xc) / (0.3 * width);
      double vy = max_speed * (0.25 + 0.75 * std::exp(-s * s));
      double vx = -0.15 * max_speed * (p.x - xc) / (width / 2.0);
      p.ux = rho * p.ux + std::sqrt(1 - rho * rho) * sigma_u * normal(rng);
      p.uy = rho * p.uy + std::sqrt(1 - rho * rho) * sigma_u * normal(rng);
      vx += p.ux, vy += p.uy;
      const double speed = std::hypot(vx, vy);
      if (speed > max_speed) vx *= max_speed / speed, vy *= max_speed / speed;
      p.x += vx, p.y += vy;
    }
  }
  std::sort(out.begin(), out.end(),
            [](const auto& l, const auto& r) { return std::tie(l.frame, l.particle) < std::tie(r.frame, r.particle); });
  return out;
}

}  // namespace ptv::test
