#pragma once
// Order statistics shared by every module (inputs taken by value: callers keep theirs).
// An empty input gives NaN: callers decide what "no data" means for them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

namespace ptv {

/// Quantile q in [0, 1] with linear interpolation between order statistics
/// (type 7 of Hyndman & Fan, numpy's default); NaN for an empty input.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

/// Median of v (reordered; mean of the two middle values for an even count)
/// in O(n), for buffers the caller reuses; NaN if empty.
inline double median_in_place(std::span<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

/// Median (mean of the two middle values for an even count) in O(n); NaN if empty.
inline double median(std::vector<double> v) { return median_in_place(v); }

/// The upper median: the middle value for an odd count, the larger of the two
/// middle values for an even one (always one of the inputs; Python's
/// statistics.median_high). v is reordered; NaN if empty. The detector's
/// outline fits trim and grade by it (their tuned thresholds assume it).
inline double median_high_in_place(std::span<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
inline double median_high(std::vector<double> v) { return median_high_in_place(v); }

/// 1.4826 * median |v - median(v)|: the standard deviation for Gaussian data,
/// unmoved by a minority of outliers; NaN if empty.
inline double mad_sigma(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double m = median(v);
  std::vector<double> d(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) d[i] = std::fabs(v[i] - m);
  return 1.4826 * median(std::move(d));
}

}  // namespace ptv
