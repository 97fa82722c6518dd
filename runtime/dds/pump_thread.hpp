// A thread that runs one pump function whenever it is woken, and at least every period.
// wake() is real-time safe (a sem_post: no lock, no allocation, never blocks), so the loop
// thread can nudge the DDS thread right after handing it a sample.
#pragma once

#include <semaphore.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

namespace helix::dds {

class PumpThread {
 public:
  PumpThread(std::function<void()> pump, std::chrono::microseconds period);
  ~PumpThread();  // stops and joins
  PumpThread(const PumpThread&) = delete;
  PumpThread& operator=(const PumpThread&) = delete;

  void wake() noexcept;
  void stop();

 private:
  void run();

  std::function<void()> pump_;
  std::chrono::microseconds period_;
  sem_t wake_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helix::dds
