#pragma once
// Small order statistics used inside ptv::flow (copies; inputs untouched).
#include <algorithm>
#include <cmath>
#include <vector>

namespace ptv::flow::detail {

/// Quantile q in [0, 1] with linear interpolation; NaN for an empty input.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

/// 1.4826 * median |v - median(v)|: the standard deviation for Gaussian data.
inline double mad_sigma(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  const double m = median(v);
  std::vector<double> d(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) d[i] = std::fabs(v[i] - m);
  return 1.4826 * median(std::move(d));
}

}  // namespace ptv::flow::detail
