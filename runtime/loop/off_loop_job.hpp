// Work the control loop needs done but cannot afford in one tick (planning and checking a
// 256-waypoint trajectory takes up to about 15 ms): the loop fills a job's inputs, hands it
// over (ControllerIo::run_off_loop) and polls done() on later ticks; the job's memory belongs
// to the loop again once done() is true. Handing over and polling are one atomic each, so the
// loop never waits for the thread that runs the job.
#pragma once

#include <atomic>

namespace helix::runtime {

class OffLoopJob {
 public:
  virtual ~OffLoopJob() = default;

  // True from hand-over until run() has returned.
  bool busy() const { return busy_.load(std::memory_order_acquire); }

  // The loop, before handing the job over.
  void mark_busy() { busy_.store(true, std::memory_order_relaxed); }
  // The loop, when the hand-over was refused (the job was never run).
  void unmark_busy() { busy_.store(false, std::memory_order_release); }
  // Whoever runs the job (a worker thread, or the loop itself in deterministic runs).
  void execute() {
    run();
    busy_.store(false, std::memory_order_release);
  }

 protected:
  virtual void run() = 0;

 private:
  std::atomic<bool> busy_{false};
};

}  // namespace helix::runtime
