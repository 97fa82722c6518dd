// A thread that runs one pump function whenever it is woken, and at least every period.
// wake() is real-time safe (no lock, no allocation, never blocks), so the loop thread can
// nudge the DDS thread right after handing it a sample. Wakes coalesce: only the first wake
// since the thread last finished pumping posts the semaphore (a futex syscall when the thread
// sleeps); a wake while the thread is waking up or pumping is one atomic add, and the thread
// pumps once more before it sleeps. So a tick that hands over a joint state, a joint command
// and a status costs one sem_post, not three.
#pragma once

#include <semaphore.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <thread>

namespace helix::dds {

class PumpThread {
 public:
  PumpThread(std::function<void()> pump, std::chrono::microseconds period);
  ~PumpThread();  // stops and joins
  PumpThread(const PumpThread&) = delete;
  PumpThread& operator=(const PumpThread&) = delete;

  // Any thread. Everything handed over before the call is seen by a pump that starts after it.
  void wake() noexcept;
  void stop();

  // Semaphore posts wake() made so far (not counting stop's): how often it cost a syscall.
  uint64_t posts() const { return posts_.load(std::memory_order_relaxed); }

 private:
  void run();
  void pump_until_no_new_wakes();

  std::function<void()> pump_;
  std::chrono::microseconds period_;
  sem_t wake_{};
  // Wakes since the thread last found none new (it resets this to 0 before it sleeps): the
  // wake that finds 0 posts.
  std::atomic<uint32_t> wakes_{0};
  std::atomic<uint64_t> posts_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helix::dds
