#pragma once
// A fixed team of threads that runs one task per call, for the force loop
// (private to the dem module). The caller is thread 0; the others wait for
// the next task by spinning briefly, then sleeping on an atomic (C++20
// wait/notify, a futex on Linux): a step lasts ~0.1 ms, too short to
// start threads per step, and on a machine shared with other jobs a team
// that only spins would take the CPU from the thread doing the work.
#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

namespace ptv::dem::detail {

class ThreadPool {
 public:
  /// `threads` >= 1 in total, counting the caller.
  explicit ThreadPool(int threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
  }
  ~ThreadPool() {
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (auto& w : workers_) w.join();
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs task(t) for every t in [0, size()), t = 0 on the calling thread, and
  /// returns when all have returned. The task must not throw.
  void run(const std::function<void(int)>& task) {
    task_ = &task;
    pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    task(0);
    for (int spin = 0; spin < kSpins && pending_.load(std::memory_order_acquire) != 0; ++spin) pause();
    for (int p; (p = pending_.load(std::memory_order_acquire)) != 0;) pending_.wait(p, std::memory_order_acquire);
  }

 private:
  static constexpr int kSpins = 200;  ///< pause instructions (a few microseconds) before sleeping

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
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
      (*task_)(t);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace ptv::dem::detail
