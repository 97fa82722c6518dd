// A stop request another thread or a signal handler can raise and the loop polls once a tick.
// std::atomic<bool> is lock-free here (checked below), so setting it from a signal handler is
// async-signal-safe.
#pragma once

#include <atomic>

namespace helix::runtime {

class StopFlag {
 public:
  void request() { requested_.store(true, std::memory_order_relaxed); }
  bool requested() const { return requested_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> requested_{false};
  static_assert(std::atomic<bool>::is_always_lock_free);
};

}  // namespace helix::runtime
