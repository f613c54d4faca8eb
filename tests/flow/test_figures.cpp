// Figure data decimated to the pixel columns (issue 23, item 22): each column keeps
// its first and last sample and its extremes, checked against a direct computation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "ptv/plot/decimate.hpp"

namespace {

// The column of x over [x0, x1] in n columns, the convention of the header (edges clamped).
int column(double x, double x0, double x1, int n) {
  const int c = static_cast<int>(std::floor((x - x0) / (x1 - x0) * n));
  return std::clamp(c, 0, n - 1);
}

struct ColumnTruth {
  std::size_t count = 0, first = 0, last = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
};

// Per column, straight from every sample.
std::vector<ColumnTruth> truth(const std::vector<double>& x, const std::vector<double>& y, double x0, double x1, int n) {
  std::vector<ColumnTruth> t(n);
  for (std::size_t i = 0; i < x.size(); ++i) {
    auto& c = t[column(x[i], x0, x1, n)];
    if (c.count++ == 0) c.first = i;
    c.last = i;
    c.lo = std::min(c.lo, y[i]);
    c.hi = std::max(c.hi, y[i]);
  }
  return t;
}

}  // namespace

TEST(MinMaxPerColumn, KeepsEachColumnsExtremesFirstAndLastSample) {
  // A noisy random walk of 200,000 samples at irregular times, over 700 columns.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> step(0.0, 1.0);
  std::uniform_real_distribution<double> dt(0.5e-4, 1.5e-4);
  std::vector<double> x, y;
  double t = 3.0, v = 0.0;
  for (int i = 0; i < 200000; ++i) {
    x.push_back(t += dt(rng));
    y.push_back(v += step(rng));
  }
  const int n = 700;
  const double x0 = x.front(), x1 = x.back();
  const auto kept = ptv::plot::min_max_per_column(x, y, x0, x1, n);
  ASSERT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  ASSERT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end()) << "an index kept twice";
  EXPECT_LE(kept.size(), 4u * n);

  const auto want = truth(x, y, x0, x1, n);
  std::vector<ColumnTruth> got(n);
  std::vector<std::vector<std::size_t>> in_column(n);
  for (std::size_t i : kept) {
    const int c = column(x[i], x0, x1, n);
    in_column[c].push_back(i);
    got[c].lo = std::min(got[c].lo, y[i]);
    got[c].hi = std::max(got[c].hi, y[i]);
  }
  for (int c = 0; c < n; ++c) {
    ASSERT_GT(want[c].count, 4u) << "the test needs full columns";
    EXPECT_EQ(got[c].lo, want[c].lo) << "column " << c;
    EXPECT_EQ(got[c].hi, want[c].hi) << "column " << c;
    EXPECT_LE(in_column[c].size(), 4u) << "column " << c;
    EXPECT_EQ(in_column[c].front(), want[c].first) << "column " << c;
    EXPECT_EQ(in_column[c].back(), want[c].last) << "column " << c;
  }
}

TEST(MinMaxPerColumn, ShortSeriesComeBackWholeAndBadSamplesAreDropped) {
  const std::vector<double> x = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<double> y = {5, 3, 8, 1, 9, 2, 7, 4, 6, 0};
  std::vector<std::size_t> all(10);
  for (std::size_t i = 0; i < 10; ++i) all[i] = i;
  EXPECT_EQ(ptv::plot::min_max_per_column(x, y, 0, 9, 5), all);      // 2 a column
  EXPECT_EQ(ptv::plot::min_max_per_column(x, y, 0, 9, 1000), all);   // 1 a column
  EXPECT_EQ(ptv::plot::min_max_per_column(x, y, 9, 9, 10), all);     // no range: all kept
  // One column of 10: first (0), lowest (9, also last), highest (4).
  EXPECT_EQ(ptv::plot::min_max_per_column(x, y, 0, 9, 1), (std::vector<std::size_t>{0, 4, 9}));
  y[4] = std::nan("");
  y[9] = std::numeric_limits<double>::infinity();
  // Without samples 4 and 9: first 0, lowest 3, highest 2, last 8.
  EXPECT_EQ(ptv::plot::min_max_per_column(x, y, 0, 9, 1), (std::vector<std::size_t>{0, 2, 3, 8}));
}
