#include "ptv/analysis/order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "ptv/core/error.hpp"

namespace ptv::analysis {
namespace {

double radius_of(const TrajectoryPoint& q, std::optional<double> disk_diameter_mm) {
  const double r = disk_diameter_mm ? 0.5 * *disk_diameter_mm : q.r_mm;
  if (!(r > 0))
    throw InputError(describe("psi6", "frame " + std::to_string(q.frame) + ", id " + std::to_string(q.id) +
                                          ": radius r_mm is 0 and no nominal disk diameter is set"));
  return r;
}

struct Candidate {
  double dist2 = 0, dx = 0, dy = 0;
};

}  // namespace

std::vector<GrainOrder> psi6_in_region(const std::vector<TrajectoryPoint>& pts, const Rect& region,
                                       std::optional<double> disk_diameter_mm) {
  std::vector<GrainOrder> out;
  if (pts.empty()) return out;
  double r_max = 0;
  for (const auto& q : pts) r_max = std::max(r_max, radius_of(q, disk_diameter_mm));
  // Only grains within the largest cutoff of the region can be neighbours.
  const double reach = kPsi6CutoffFactor * 2 * r_max;
  std::vector<std::size_t> near;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (pts[k].x_mm >= region.x0 - reach && pts[k].x_mm <= region.x1 + reach && pts[k].y_mm >= region.y0 - reach &&
        pts[k].y_mm <= region.y1 + reach)
      near.push_back(k);
  std::vector<Candidate> c;
  for (std::size_t j : near) {
    const auto& p = pts[j];
    if (!region.contains(p.x_mm, p.y_mm)) continue;
    const double rj = radius_of(p, disk_diameter_mm);
    c.clear();
    for (std::size_t k : near) {
      if (k == j) continue;
      const double dx = pts[k].x_mm - p.x_mm, dy = pts[k].y_mm - p.y_mm, d2 = dx * dx + dy * dy;
      const double cut = kPsi6CutoffFactor * (rj + radius_of(pts[k], disk_diameter_mm));
      if (d2 <= cut * cut) c.push_back({d2, dx, dy});
    }
    const auto n = std::min<std::size_t>(c.size(), kPsi6MaxNeighbours);
    std::partial_sort(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n), c.end(),
                      [](const Candidate& a, const Candidate& b) { return a.dist2 < b.dist2; });
    std::complex<double> sum{0, 0};
    for (std::size_t i = 0; i < n; ++i) sum += std::polar(1.0, 6.0 * std::atan2(c[i].dy, c[i].dx));
    out.push_back({j, sum / static_cast<double>(kPsi6MaxNeighbours), static_cast<int>(n)});
  }
  return out;
}

}  // namespace ptv::analysis
