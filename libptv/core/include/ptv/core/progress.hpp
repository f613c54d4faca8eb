#pragma once
// Progress lines on stderr for long runs: "<label> 120/1000 (12%)  85.3 <unit>/s  ETA 10 s".
// Rate-limited (at most one line per `interval_s`), silent when total is small
// or when disabled (e.g. --quiet), and always prints a final line on finish().
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace ptv {

/// What a Progress reports to an observer: every update() and finish().
struct ProgressEvent {
  const std::string& label;
  const std::string& unit;
  std::int64_t done;
  std::int64_t total;  ///< <= 0: unknown
  bool finished;       ///< finish() was called
  bool enabled;        ///< the Progress was made enabled (e.g. not --quiet)
};

/// Front ends other than the command (the Python module) show progress their
/// own way and interrupt long calls from it: while an observer is installed
/// on a thread, each Progress made on that thread calls it on every update()
/// and finish(), even when disabled, instead of printing; the observer may
/// throw to abandon the job (the exception leaves update()). Not installed:
/// the lines on stderr.
using ProgressObserver = std::function<void(const ProgressEvent&)>;

/// Installs `observer` on the calling thread for the guard's lifetime (the
/// previous one is restored after).
class ScopedProgressObserver {
 public:
  explicit ScopedProgressObserver(ProgressObserver observer);
  ~ScopedProgressObserver();
  ScopedProgressObserver(const ScopedProgressObserver&) = delete;
  ScopedProgressObserver& operator=(const ScopedProgressObserver&) = delete;

 private:
  ProgressObserver previous_;
};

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
