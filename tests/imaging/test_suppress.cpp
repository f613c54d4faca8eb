// White-box tests of the suppression of overlapping detections
// (detail::suppress_overlaps; `[detect] max_overlap_frac`, min_dist_frac):
// hand-worked pairs, and a brute-force O(N^2) oracle on random candidates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../../libptv/imaging/src/internal.hpp"

using ptv::imaging::detail::Candidate;
using ptv::imaging::detail::suppress_overlaps;

namespace {

Candidate disk(double x, double y, double r, double quality) {
  Candidate c;
  c.x = x;
  c.y = y;
  c.r = r;
  c.quality = quality;
  c.ok = true;
  return c;
}

// The rule written out directly: best quality first (stable), keep a candidate
// unless it is closer than min_dist to a kept one or overlaps it by more than
// max_overlap_frac of the radii (centre distance < (1 - f)(r1 + r2)).
std::vector<Candidate> oracle(std::vector<Candidate> c, double min_dist, double f) {
  std::stable_sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.quality > b.quality; });
  std::vector<Candidate> kept;
  for (const auto& x : c) {
    bool clash = false;
    for (const auto& k : kept) {
      const double d = std::hypot(k.x - x.x, k.y - x.y);
      clash = clash || d < min_dist || d < (1 - f) * (k.r + x.r);
    }
    if (!clash) kept.push_back(x);
  }
  return kept;
}

}  // namespace

TEST(SuppressOverlaps, OverlapBeyondTheAllowedFractionDropsTheWorse) {
  // r = 12 + 12, f = 0.2: a clash below 0.8 * 24 = 19.2 px.
  auto kept = suppress_overlaps({disk(100, 100, 12, 0.5), disk(119, 100, 12, 0.9)}, 5, 0.2);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_DOUBLE_EQ(kept[0].x, 119);  // the better one, whatever the order
  kept = suppress_overlaps({disk(100, 100, 12, 0.5), disk(119.5, 100, 12, 0.9)}, 5, 0.2);
  EXPECT_EQ(kept.size(), 2u);
  // discs.toml's f = 0.3: a clash only below 16.8 px.
  EXPECT_EQ(suppress_overlaps({disk(100, 100, 12, 0.5), disk(117, 100, 12, 0.9)}, 5, 0.3).size(), 2u);
  EXPECT_EQ(suppress_overlaps({disk(100, 100, 12, 0.5), disk(116.5, 100, 12, 0.9)}, 5, 0.3).size(), 1u);
}

TEST(SuppressOverlaps, MinimumDistanceAppliesWhateverTheRadii) {
  // Tiny radii never overlap, but min_dist still makes them one detection.
  EXPECT_EQ(suppress_overlaps({disk(10, 10, 1, 0.5), disk(13, 10, 1, 0.6)}, 4, 0.2).size(), 1u);
  EXPECT_EQ(suppress_overlaps({disk(10, 10, 1, 0.5), disk(14.5, 10, 1, 0.6)}, 4, 0.2).size(), 2u);
}

TEST(SuppressOverlaps, DuplicatesCollapseToOne) {
  std::vector<Candidate> c(5, disk(50, 60, 12, 0.7));
  EXPECT_EQ(suppress_overlaps(c, 1, 0.2).size(), 1u);
}

TEST(SuppressOverlaps, EqualsTheBruteForceRuleOnRandomCandidates) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-50, 400), rad(8, 16), q(0, 1);
  for (double f : {0.05, 0.2, 0.3, 0.9}) {
    std::vector<Candidate> c;
    for (int k = 0; k < 600; ++k) c.push_back(disk(pos(rng), pos(rng), rad(rng), q(rng)));
    const auto got = suppress_overlaps(c, 10, f), want = oracle(c, 10, f);
    ASSERT_EQ(got.size(), want.size()) << "f = " << f;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].x, want[k].x);
      EXPECT_EQ(got[k].y, want[k].y);
    }
  }
}
