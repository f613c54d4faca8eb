#include "ptv/core/progress.hpp"

#include <cstdio>

namespace ptv {

namespace {
thread_local ProgressObserver observer;  // ScopedProgressObserver
}

ScopedProgressObserver::ScopedProgressObserver(ProgressObserver o) : previous_(std::move(observer)) {
  observer = std::move(o);
}

ScopedProgressObserver::~ScopedProgressObserver() { observer = std::move(previous_); }

Progress::Progress(std::string label, std::int64_t total, std::string unit, bool enabled, double interval_s)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), enabled_(enabled), interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(std::int64_t done, const std::string& extra) {
  done_ = done;
  if (observer) {
    observer(ProgressEvent{label_, unit_, done, total_, false, enabled_});
    return;
  }
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  print(done, extra, false);
}

void Progress::finish(const std::string& extra) {
  if (observer) {
    observer(ProgressEvent{label_, unit_, done_, total_, true, enabled_});
    return;
  }
  if (!enabled_) return;
  print(done_, extra, true);
}

void Progress::print(std::int64_t done, const std::string& extra, bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  char buf[256];
  if (final_line) {
    std::snprintf(buf, sizeof buf, "%s: %lld %s in %.1f s (%.3g %s/s)", label_.c_str(),
                  static_cast<long long>(done), unit_.c_str(), elapsed, rate, unit_.c_str());
  } else if (total_ > 0) {
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    std::snprintf(buf, sizeof buf, "%s: %lld/%lld %s (%.0f%%)  %.3g %s/s  ETA %.0f s", label_.c_str(),
                  static_cast<long long>(done), static_cast<long long>(total_), unit_.c_str(),
                  100.0 * static_cast<double>(done) / static_cast<double>(total_), rate, unit_.c_str(), eta);
  } else {
    std::snprintf(buf, sizeof buf, "%s: %lld %s  %.3g %s/s", label_.c_str(), static_cast<long long>(done),
                  unit_.c_str(), rate, unit_.c_str());
  }
  std::fprintf(stderr, "%s%s%s\n", buf, extra.empty() ? "" : "  ", extra.c_str());
  std::fflush(stderr);
}

}  // namespace ptv
