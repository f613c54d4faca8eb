#pragma once
// Numerically stable accumulators: shifted Welford mean/variance and block
// standard errors for correlated samples.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace ptv::analysis {

/// Welford's running mean and variance on values shifted by the first value
/// (x - K). The shift keeps the deviations small when the mean is large
/// compared with the spread (e.g. 1e6 mm/s +- 1e-3 mm/s keeps its variance to
/// ~1e-10 relative); the recurrence never forms sum(x^2) - sum(x)^2.
class Welford {
 public:
  void add(double x);
  std::int64_t count() const { return n_; }
  /// Absent when no value was added.
  std::optional<double> mean() const;
  /// <(x - <x>)^2> (divide by N, the paper's spatiotemporal average); absent when N < 2.
  std::optional<double> variance_population() const;

 private:
  std::int64_t n_ = 0;
  double shift_ = 0, mean_ = 0, m2_ = 0;  // mean_ of (x - shift_)
};

/// Standard error of the ratio estimator sum(block_sums) / sum(block_counts)
/// from per-block sums and counts (blocks of consecutive frames):
///   SE^2 = B/(B-1) * sum_b (n_b/N)^2 (Q_b - Q)^2,  Q_b = S_b/n_b,  Q = S/N,
/// over the B blocks with n_b > 0. With equal n_b it is the usual
/// std(block means)/sqrt(B). Absent when fewer than 2 non-empty blocks.
std::optional<double> block_standard_error(const std::vector<double>& block_sums,
                                           const std::vector<double>& block_counts);

/// Convenience for a time series with one value per frame: blocks of
/// `block_length` consecutive values (the last may be shorter).
std::optional<double> block_standard_error_series(const std::vector<double>& values, std::size_t block_length);

/// Frames per block for `n_frames` frames split into about `n_blocks` blocks
/// (ceil(n_frames / n_blocks), at least 1).
std::size_t block_length_for(std::size_t n_frames, std::size_t n_blocks);

}  // namespace ptv::analysis
