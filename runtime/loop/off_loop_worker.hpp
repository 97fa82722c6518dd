// The thread that runs OffLoopJobs for a real-time loop (helixd's DDS bridge owns one). One job
// at a time: submit() refuses a second while the first has not been picked up. submit() is
// real-time safe (an atomic compare-exchange and sem_post, which takes no lock); the worker
// blocks in sem_wait.
#pragma once

#include <semaphore.h>

#include <atomic>
#include <cerrno>
#include <stdexcept>
#include <thread>

#include "loop/off_loop_job.hpp"

namespace helix::runtime {

class OffLoopWorker {
 public:
  OffLoopWorker() {
    if (sem_init(&wake_, 0, 0) != 0) throw std::runtime_error("OffLoopWorker: sem_init failed");
    thread_ = std::thread([this] { run(); });
  }
  // Runs the job still pending, if any, then joins.
  ~OffLoopWorker() {
    stop_.store(true, std::memory_order_release);
    sem_post(&wake_);
    thread_.join();
    sem_destroy(&wake_);
  }
  OffLoopWorker(const OffLoopWorker&) = delete;
  OffLoopWorker& operator=(const OffLoopWorker&) = delete;

  // False (the job not busy, not run) when another job has not been picked up yet.
  bool submit(OffLoopJob& job) {
    OffLoopJob* expected = nullptr;
    job.mark_busy();
    if (!pending_.compare_exchange_strong(expected, &job, std::memory_order_acq_rel)) {
      job.unmark_busy();
      return false;
    }
    sem_post(&wake_);
    return true;
  }

 private:
  void run() {
    for (;;) {
      while (sem_wait(&wake_) != 0 && errno == EINTR) {
      }
      if (OffLoopJob* job = pending_.exchange(nullptr, std::memory_order_acq_rel)) job->execute();
      if (stop_.load(std::memory_order_acquire) && pending_.load(std::memory_order_acquire) == nullptr) return;
    }
  }

  sem_t wake_{};
  std::atomic<OffLoopJob*> pending_{nullptr};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helix::runtime
