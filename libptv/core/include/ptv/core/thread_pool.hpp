#pragma once
// A fixed team of threads that runs the tasks 0..size()-1 of one call: the
// DEM's force loop, the detector's track-guided refinement. Task t is claimed by worker t,
// or by the caller when worker t has not started it yet: on a machine shared
// with other jobs a worker may not be scheduled for milliseconds, and the
// caller then does its task instead of waiting. Which thread runs a task
// does not change its result. Idle workers spin briefly, then sleep on an
// atomic (C++20 wait/notify, a futex on Linux): a DEM step lasts ~0.1 ms,
// a guided frame ~1-5 ms, too short to start threads for each.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"

namespace ptv {

/// A thread count a user asked for (`where`: the flag or keyword): at least 1,
/// at most the cores of this machine (more only slows the work down, and each
/// thread costs a stack). ConfigError naming `where` and the value otherwise.
inline void check_thread_count(long long threads, const std::string& where) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (threads < 1) throw ConfigError(describe(where, "must be >= 1 (" + std::to_string(threads) + ")"));
  if (cores > 0 && static_cast<unsigned long long>(threads) > cores)
    throw ConfigError(describe(where, std::to_string(threads) + " is more than the " + std::to_string(cores) +
                                          " cores of this machine"));
}

class ThreadPool {
 public:
  /// `threads` >= 1 in total, counting the caller. A thread the system
  /// cannot start (e.g. under a memory limit) is a ptv::Error naming it and
  /// `purpose` ("the force loop"); the threads already started are stopped and
  /// joined first.
  explicit ThreadPool(int threads, const std::string& purpose = "the worker team") : claimed_(new std::atomic<std::uint64_t>[static_cast<std::size_t>(threads)]) {
    for (int t = 0; t < threads; ++t) claimed_[static_cast<std::size_t>(t)].store(0);
    try {
      for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
    } catch (const std::system_error& e) {
      const std::size_t started = workers_.size();
      stop_all();
      throw Error("cannot start thread " + std::to_string(started + 2) + " of " + std::to_string(threads) + " for " +
                  purpose + " (" + e.what() + "): use fewer " + option("threads"));
    }
  }
  ~ThreadPool() { stop_all(); }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs task(t) once for every t in [0, size()) and returns when all have
  /// returned. The task must not throw.
  void run(const std::function<void(int)>& task) {
    const int n = size();
    task_ = &task;
    done_.store(0, std::memory_order_relaxed);
    const std::uint64_t g = generation_.fetch_add(1, std::memory_order_acq_rel) + 1;
    generation_.notify_all();
    task(0);
    int mine = 1;  // tasks done on this thread
    for (int t = 1; t < n; ++t)
      if (claim(t, g)) {
        task(t);
        ++mine;
      }
    const int others = n - mine;  // claimed by workers: wait for those
    for (int spin = 0; spin < kSpins && done_.load(std::memory_order_acquire) != others; ++spin) pause();
    for (int d; (d = done_.load(std::memory_order_acquire)) != others;) done_.wait(d, std::memory_order_acquire);
  }

 private:
  void stop_all() {
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (auto& w : workers_) w.join();
    workers_.clear();
  }

  // Pause instructions before an idle thread sleeps: a few hundred
  // microseconds (10-40 ns per pause, by CPU), longer than the serial part of
  // a step and than the record/checkpoint work between steps of ~2000 grains,
  // so a worker is awake when the next step's task comes; waking a sleeping
  // thread costs about as much as a whole step. Measured on the settled
  // 1900-grain packing, idle 2-core machine (bench/dem_vs_lammps/run.sh):
  // 2 threads ran 1.17x one thread with 2000 spins, 1.56x with 20000.
  static constexpr int kSpins = 20000;

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  /// Task t of generation g, for whoever gets there first.
  bool claim(int t, std::uint64_t g) {
    std::uint64_t expected = g - 1;
    return claimed_[static_cast<std::size_t>(t)].compare_exchange_strong(expected, g, std::memory_order_acq_rel);
  }

  void work(int t) {
    std::uint64_t seen = 0;
    for (;;) {
      std::uint64_t g = generation_.load(std::memory_order_acquire);
      for (int spin = 0; spin < kSpins && g == seen; ++spin) {
        pause();
        g = generation_.load(std::memory_order_acquire);
      }
      while (g == seen) {
        generation_.wait(seen, std::memory_order_acquire);
        g = generation_.load(std::memory_order_acquire);
      }
      seen = g;
      if (stop_.load(std::memory_order_relaxed)) return;
      // A claim for generation g succeeds only while the caller is still in
      // run() for g and has not taken the task itself, so task_ is g's.
      if (!claim(t, g)) continue;
      (*task_)(t);
      done_.fetch_add(1, std::memory_order_acq_rel);
      done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> claimed_;  ///< per task: last generation it was claimed for
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> done_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace ptv
