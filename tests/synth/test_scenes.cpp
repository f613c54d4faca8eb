// Ground-truth generators: geometry checked by brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "ptv/core/error.hpp"
#include "ptv/synth/coverage.hpp"
#include "ptv/synth/scenes.hpp"

using namespace ptv::synth;

namespace {

/// Smallest gap (distance - ri - rj) over all pairs, brute force.
double min_gap(const std::vector<Disk>& d) {
  double g = 1e300;
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j)
      g = std::min(g, std::hypot(d[i].x - d[j].x, d[i].y - d[j].y) - d[i].r - d[j].r);
  return g;
}

/// Exact area fraction of the frame covered by the disks (independent sum of clipped areas).
double phi_of(const std::vector<Disk>& d, int w, int h) {
  double a = 0;
  for (const auto& k : d) a += disk_rect_area(k.x, k.y, k.r, -0.5, w - 0.5, -0.5, h - 0.5);
  return a / (double(w) * h);
}

}  // namespace

TEST(DensePacking, NoOverlapAndRequestedPhi) {
  const double r = 6.35 / 2 / 0.26;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto d = dense_packing(416, 440, r, 0.80, seed);
    EXPECT_GE(min_gap(d), -1e-9) << seed;
    EXPECT_NEAR(phi_of(d, 416, 440), 0.80, 0.02) << seed;
  }
}

TEST(DensePacking, PolydisperseAndDeterministic) {
  // Lattice spacing follows the largest radius: the hexagonal maximum is
  // 0.9069 <r^2> / r_max^2 = 0.823 here.
  const auto d = dense_packing(300, 200, 10.0, 0.78, 7, 0.5);
  EXPECT_GE(min_gap(d), -1e-9);
  EXPECT_NEAR(phi_of(d, 300, 200), 0.78, 0.02);
  double rmin = 1e9, rmax = 0;
  for (const auto& k : d) rmin = std::min(rmin, k.r), rmax = std::max(rmax, k.r);
  EXPECT_GE(rmin, 9.5);
  EXPECT_LE(rmax, 10.5);
  EXPECT_GT(rmax - rmin, 0.8);
  EXPECT_THROW(dense_packing(300, 200, 10.0, 0.75, 7, 1.5), ptv::ConfigError);  // max 0.691
  const auto again = dense_packing(300, 200, 10.0, 0.78, 7, 0.5);
  ASSERT_EQ(again.size(), d.size());
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d[i].x, again[i].x);
}

TEST(DensePacking, ImpossiblePhiIsRefused) {
  EXPECT_THROW(dense_packing(200, 200, 10.0, 0.95, 1), ptv::ConfigError);
  EXPECT_THROW(dense_packing(200, 200, -1.0, 0.5, 1), ptv::ConfigError);
}

/// Checks every promise of flow_tracks by brute force on its output.
void check_flow(int w, int h, double r, double phi, int n, double vmax, std::uint64_t seed, double phi_tol = 0.03) {
  SCOPED_TRACE(::testing::Message() << w << "x" << h << " phi " << phi << " vmax " << vmax << " seed " << seed);
  const auto tracks = flow_tracks(w, h, r, phi, n, vmax, seed);
  std::map<std::int64_t, std::vector<Disk>> frames;
  std::map<std::pair<std::int64_t, std::int64_t>, const ptv::PixelTrackPoint*> at;
  for (const auto& p : tracks) {
    frames[p.frame].push_back({p.x, p.y, p.r});
    EXPECT_TRUE(at.emplace(std::make_pair(p.particle, p.frame), &p).second) << "duplicate id in a frame";
  }
  ASSERT_EQ(frames.size(), std::size_t(n));
  double max_step = 0, sum_speed = 0;
  std::size_t steps = 0;
  std::set<std::int64_t> gone_then_back;
  for (const auto& [key, p] : at) {
    EXPECT_DOUBLE_EQ(p->r, r);
    auto next = at.find({key.first, key.second + 1});
    if (next == at.end()) {
      // Once out of view a particle never returns with the same id.
      for (auto f = key.second + 2; f < n; ++f)
        if (at.count({key.first, f})) gone_then_back.insert(key.first);
      continue;
    }
    const double s = std::hypot(next->second->x - p->x, next->second->y - p->y);
    max_step = std::max(max_step, s), sum_speed += s, ++steps;
  }
  EXPECT_TRUE(gone_then_back.empty());
  EXPECT_LE(max_step, vmax + 1e-9);
  EXPECT_GT(max_step, 0.5 * vmax);        // the flow does reach high speed near the exit
  EXPECT_GT(sum_speed / steps, 0.1 * vmax);  // and the bulk moves
  for (const auto& [f, d] : frames) {
    EXPECT_GE(min_gap(d), -1e-9) << "frame " << f;
    EXPECT_NEAR(phi_of(d, w, h), phi, phi_tol) << "frame " << f;  // density kept as grains flow in
  }
  // Particles leave at the bottom and enter from above: the sets of ids differ.
  std::set<std::int64_t> first, last;
  for (const auto& p : tracks) {
    if (p.frame == 0) first.insert(p.particle);
    if (p.frame == n - 1) last.insert(p.particle);
  }
  std::size_t new_ids = 0;
  for (auto id : last) new_ids += !first.count(id);
  EXPECT_GT(new_ids, 0u);
  // Sorted by (frame, particle).
  for (std::size_t i = 1; i < tracks.size(); ++i)
    EXPECT_TRUE(tracks[i - 1].frame < tracks[i].frame ||
                (tracks[i - 1].frame == tracks[i].frame && tracks[i - 1].particle < tracks[i].particle));
}

TEST(FlowTracks, NoOverlapSpeedCapStableIdsAndOutflow) { check_flow(300, 320, 12.21, 0.80, 30, 8.0, 5); }

TEST(FlowTracks, PaperScaleSeeds) {
  // The sample clip's crop and speed, and the seeds that failed before the relaxation fix.
  for (std::uint64_t seed : {1u, 5u, 21u}) check_flow(416, 440, 6.35 / 2 / 0.26, 0.80, 40, 4.0, seed);
}

TEST(FlowTracks, DenserPacking) {
  // Near the hexagonal limit the pushes dilate the flow a little (measured 0.85 -> 0.817 by frame 15).
  check_flow(300, 300, 12.21, 0.85, 25, 4.0, 2, 0.05);
}

TEST(FlowTracks, BadArgumentsThrow) {
  EXPECT_THROW(flow_tracks(300, 300, 12.2, 0.8, 0, 4.0, 1), ptv::ConfigError);
  EXPECT_THROW(flow_tracks(300, 300, 12.2, 0.8, 10, -1.0, 1), ptv::ConfigError);
  EXPECT_THROW(flow_tracks(300, 300, 12.2, 0.95, 10, 4.0, 1), ptv::ConfigError);
}

namespace {

/// Centre distances of each disk to its nearest neighbour.
std::vector<double> nearest_distances(const std::vector<Disk>& d) {
  std::vector<double> out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    double best = 1e300;
    for (std::size_t j = 0; j < d.size(); ++j)
      if (j != i) best = std::min(best, std::hypot(d[i].x - d[j].x, d[i].y - d[j].y));
    out.push_back(best);
  }
  return out;
}

/// Number of neighbours within `dist` of each disk.
std::vector<int> contact_counts(const std::vector<Disk>& d, double dist) {
  std::vector<int> out(d.size(), 0);
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = 0; j < d.size(); ++j)
      if (j != i && std::hypot(d[i].x - d[j].x, d[i].y - d[j].y) <= dist) ++out[i];
  return out;
}

}  // namespace

TEST(LatticePacking, TangentNeighboursAtTheRequestedSpacing) {
  LatticeOptions o;
  o.r_px = 12.2, o.gap_px = 0.0, o.seed = 5;
  const auto d = lattice_packing(300, 300, o);
  EXPECT_GE(min_gap(d), -1e-9);
  // A perfect triangular crystal: every nearest distance is 2 r, and an inner
  // disk touches six neighbours.
  for (double dist : nearest_distances(d)) EXPECT_NEAR(dist, 2 * o.r_px, 1e-9);
  const auto counts = contact_counts(d, 2 * o.r_px + 1e-6);
  int inner = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i].x > 40 && d[i].x < 260 && d[i].y > 40 && d[i].y < 260) {
      EXPECT_EQ(counts[i], 6);
      ++inner;
    }
  EXPECT_GT(inner, 40);
  // Hexagonal packing fraction pi / (2 sqrt 3) = 0.9069, to the border's share.
  EXPECT_NEAR(phi_of(d, 300, 300), 0.9069, 0.02);
}

TEST(LatticePacking, GapAndJitterKeepDisksApart) {
  LatticeOptions o;
  o.r_px = 12.2, o.gap_px = 0.3, o.jitter_px = 5.0, o.seed = 9;  // jitter is capped at gap / 2
  const auto d = lattice_packing(300, 300, o);
  EXPECT_GE(min_gap(d), -1e-9);
  const auto near = nearest_distances(d);
  const double lo = *std::min_element(near.begin(), near.end()), hi = *std::max_element(near.begin(), near.end());
  EXPECT_GE(lo, 2 * 12.2 - 1e-9);
  EXPECT_LE(hi, 2 * 12.2 + 0.3 + 0.3 + 1e-9);
  EXPECT_GT(hi - lo, 0.05);  // the jitter did move the centres
}

TEST(LatticePacking, GrainsVacanciesAndFaults) {
  LatticeOptions o;
  o.r_px = 12.2, o.gap_px = 0.1, o.grains = 4, o.vacancy_frac = 0.05, o.faults = 2, o.seed = 3;
  const auto d = lattice_packing(500, 500, o);
  EXPECT_GE(min_gap(d), -1e-9);
  LatticeOptions full = o;
  full.vacancy_frac = 0;
  const auto f = lattice_packing(500, 500, full);
  // Vacancies are a share of the sites: 5 % +- 3 sigma of a binomial draw.
  const double share = 1.0 - double(d.size()) / f.size();
  EXPECT_NEAR(share, 0.05, 3 * std::sqrt(0.05 * 0.95 / f.size()) + 1e-3);
  // Grain boundaries and faults: not every inner disk has six contacts, but most do (crystals).
  const auto counts = contact_counts(f, 2 * o.r_px + o.gap_px + 1e-6);
  int inner = 0, six = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i].x > 40 && f[i].x < 460 && f[i].y > 40 && f[i].y < 460) ++inner, six += counts[i] == 6;
  EXPECT_GT(six, inner * 6 / 10);
  EXPECT_LT(six, inner);
  // Deterministic for a seed.
  const auto again = lattice_packing(500, 500, o);
  ASSERT_EQ(again.size(), d.size());
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(again[i].x, d[i].x);
}

TEST(LatticePacking, FaultMakesSquareContacts) {
  LatticeOptions o;
  o.r_px = 10, o.gap_px = 0.0, o.faults = 1, o.seed = 2;
  const auto d = lattice_packing(400, 400, o);
  EXPECT_GE(min_gap(d), -1e-9);
  // Across the fault a disk has 4 or 5 contacts (two rows square stacked); with none, all inner have 6.
  const auto counts = contact_counts(d, 2 * o.r_px + 1e-6);
  int fewer = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i].x > 40 && d[i].x < 360 && d[i].y > 40 && d[i].y < 360) fewer += counts[i] < 6;
  EXPECT_GE(fewer, 10);
}

TEST(LatticePacking, RejectsBadOptions) {
  LatticeOptions o;
  o.gap_px = -0.1;
  EXPECT_THROW(lattice_packing(100, 100, o), ptv::ConfigError);
  o = {};
  o.grains = 0;
  EXPECT_THROW(lattice_packing(100, 100, o), ptv::ConfigError);
  o = {};
  o.vacancy_frac = 0.9;
  EXPECT_THROW(lattice_packing(100, 100, o), ptv::ConfigError);
  EXPECT_THROW(lattice_packing(0, 100, LatticeOptions{}), ptv::ConfigError);
}
