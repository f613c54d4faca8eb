#include "ptv/analysis/accumulate.hpp"

#include <algorithm>
#include <cmath>

namespace ptv::analysis {

void Welford::add(double x) {
  if (n_ == 0) shift_ = x;
  const double y = x - shift_;
  ++n_;
  const double delta = y - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (y - mean_);
}

std::optional<double> Welford::mean() const {
  if (n_ == 0) return std::nullopt;
  return shift_ + mean_;
}

std::optional<double> Welford::variance_population() const {
  if (n_ < 2) return std::nullopt;
  return std::max(0.0, m2_ / static_cast<double>(n_));
}

std::optional<double> block_standard_error(const std::vector<double>& block_sums,
                                           const std::vector<double>& block_counts) {
  double total_sum = 0, total_count = 0;
  std::size_t nonempty = 0;
  const std::size_t n = std::min(block_sums.size(), block_counts.size());
  for (std::size_t b = 0; b < n; ++b) {
    if (block_counts[b] <= 0) continue;
    total_sum += block_sums[b];
    total_count += block_counts[b];
    ++nonempty;
  }
  if (nonempty < 2 || total_count <= 0) return std::nullopt;
  const double q = total_sum / total_count;
  double acc = 0;
  for (std::size_t b = 0; b < n; ++b) {
    if (block_counts[b] <= 0) continue;
    const double w = block_counts[b] / total_count;
    const double d = block_sums[b] / block_counts[b] - q;
    acc += w * w * d * d;
  }
  const double B = static_cast<double>(nonempty);
  return std::sqrt(B / (B - 1.0) * acc);
}

std::optional<double> block_standard_error_series(const std::vector<double>& values, std::size_t block_length) {
  if (block_length == 0) block_length = 1;
  const std::size_t nb = (values.size() + block_length - 1) / block_length;
  std::vector<double> sums(nb, 0.0), counts(nb, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    sums[i / block_length] += values[i];
    counts[i / block_length] += 1.0;
  }
  return block_standard_error(sums, counts);
}

std::size_t block_length_for(std::size_t n_frames, std::size_t n_blocks) {
  if (n_blocks == 0) n_blocks = 1;
  return std::max<std::size_t>(1, (n_frames + n_blocks - 1) / n_blocks);
}

}  // namespace ptv::analysis
