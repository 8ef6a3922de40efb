// WorkerTeam: tasks are taken from an atomic counter and every helper reports the end of each
// batch, so the next batch never meets a helper still in the last one. The compression hands out
// a batch every few hundred microseconds at 10⁴ spheres, faster than a sleeping thread wakes, so
// waiting threads spin for a while before they sleep.
#include "arches/generator/WorkerTeam.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace arches::generator {

namespace {

void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

constexpr auto kSpin = std::chrono::microseconds(200);

}  // namespace

WorkerTeam::WorkerTeam(int threads) {
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument("thread count " + std::to_string(threads) + " must lie in [1, " +
                                std::to_string(kMaxThreads) + "]");
  helpers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this] { helperLoop(); });
}

WorkerTeam::~WorkerTeam() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (auto& h : helpers_) h.join();
}

template <class Done>
void WorkerTeam::waitFor(std::condition_variable& wake, Done done) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) {
      std::unique_lock lock(mutex_);
      wake.wait(lock, done);
      return;
    }
    relax();
  }
}

void WorkerTeam::run(std::size_t n, const std::function<void(std::size_t)>& task) {
  task_ = &task;
  n_tasks_ = n;
  next_task_.store(0, std::memory_order_relaxed);
  failure_ = nullptr;
  if (helpers_.empty() || n < 2) {
    work();
    task_ = nullptr;
    if (failure_) std::rethrow_exception(failure_);
    return;
  }
  helpers_done_.store(0, std::memory_order_relaxed);
  {
    // Under the lock, so that a helper between its check and its sleep cannot miss the batch.
    const std::lock_guard lock(mutex_);
    batch_.fetch_add(1, std::memory_order_release);
  }
  start_.notify_all();
  work();
  waitFor(finished_, [this] { return helpers_done_.load(std::memory_order_acquire) == helpers_.size(); });
  task_ = nullptr;
  if (failure_) std::rethrow_exception(failure_);
}

void WorkerTeam::work() {
  for (;;) {
    const std::size_t i = next_task_.fetch_add(1, std::memory_order_relaxed);
    if (i >= n_tasks_) return;
    try {
      (*task_)(i);
    } catch (...) {
      const std::lock_guard lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
    }
  }
}

void WorkerTeam::helperLoop() {
  unsigned long long seen = 0;
  for (;;) {
    waitFor(start_, [&] { return stopping_.load() || batch_.load(std::memory_order_acquire) != seen; });
    if (stopping_.load()) return;
    seen = batch_.load(std::memory_order_acquire);
    work();
    helpers_done_.fetch_add(1, std::memory_order_acq_rel);
    { const std::lock_guard lock(mutex_); }
    finished_.notify_one();
  }
}

}  // namespace arches::generator
