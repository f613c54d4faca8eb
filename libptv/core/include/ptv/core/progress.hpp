#pragma once
// Progress lines on stderr for long runs: "<label> 120/1000 (12%)  85.3 <unit>/s  ETA 10 s".
// Rate-limited (at most one line per `interval_s`), silent when total is small
// or when disabled (e.g. --quiet), and always prints a final line on finish().
#include <chrono>
#include <cstdint>
#include <string>

namespace ptv {

class Progress {
 public:
  Progress(std::string label, std::int64_t total, std::string unit = "items", bool enabled = true,
           double interval_s = 1.0);
  /// Records that `done` of `total` are complete; prints when the interval has passed.
  void update(std::int64_t done, const std::string& extra = "");
  void finish(const std::string& extra = "");

 private:
  void print(std::int64_t done, const std::string& extra, bool final_line);
  std::string label_, unit_;
  std::int64_t total_;
  bool enabled_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
  std::int64_t done_ = 0;
};

}  // namespace ptv
