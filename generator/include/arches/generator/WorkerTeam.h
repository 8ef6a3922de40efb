// A fixed team of threads that runs a batch of independent tasks and waits for all of them: the
// slab-decomposed compression runs the slabs of one colour at once with it (MonteCarlo.h). The
// calling thread works too, so a team of one is a plain loop and starts no thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace arches::generator {

class WorkerTeam {
 public:
  // Throws std::invalid_argument unless 1 <= threads <= kMaxThreads.
  explicit WorkerTeam(int threads);
  ~WorkerTeam();
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  static constexpr int kMaxThreads = 256;
  int size() const { return static_cast<int>(helpers_.size()) + 1; }

  // Calls task(i) once for every i in [0, n), spread over the team; returns when all have
  // returned. Tasks must not depend on each other. The first exception a task throws is rethrown
  // here once every task has finished. Not reentrant: one caller at a time.
  void run(std::size_t n, const std::function<void(std::size_t)>& task);

 private:
  void helperLoop();
  void work();  // takes tasks of the current batch until none is left
  // Spins for a short while, then sleeps on `wake`, until done() holds.
  template <class Done>
  void waitFor(std::condition_variable& wake, Done done);

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, finished_;
  // Written by run() only while every helper waits for the next batch (run() returns after all
  // of them reported the last one), read by the helpers after they see batch_ change.
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t n_tasks_ = 0;
  std::atomic<std::size_t> next_task_{0};
  std::atomic<std::size_t> helpers_done_{0};
  std::atomic<unsigned long long> batch_{0};
  std::atomic<bool> stopping_{false};
  std::exception_ptr failure_;  // guarded by mutex_
};

}  // namespace arches::generator
