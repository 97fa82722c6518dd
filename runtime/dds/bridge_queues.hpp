// What the two bridges between the loop and Fast DDS (DdsControllerIo, DdsArmBackend) share:
// the fixed-capacity lock-free queue type between the loop thread and a DDS thread, the
// stamped sample they carry, and the reader listener that wakes the DDS thread.
#pragma once

#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstddef>
#include <cstdint>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "dds/pump_thread.hpp"

namespace helix::dds {

// One producer, one consumer, capacity fixed at compile time: push and pop never allocate,
// lock or block (a full queue refuses the push).
template <typename T, size_t N>
using SpscQueue = boost::lockfree::spsc_queue<T, boost::lockfree::capacity<N>>;

// A loop sample with the monotonic time the loop handed it over (the wire sample's stamp).
template <typename Sample>
struct Stamped {
  Sample sample;
  uint64_t stamp_monotonic_ns;
};

// Wakes the DDS thread when a reader has data (runs on a Fast DDS receive thread). The target
// is set once the thread exists and cleared before it stops.
class WakeOnData final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit WakeOnData(const std::atomic<PumpThread*>& target) : target_(target) {}
  void on_data_available(eprosima::fastdds::dds::DataReader*) override {
    if (PumpThread* thread = target_.load(std::memory_order_acquire)) thread->wake();
  }

 private:
  const std::atomic<PumpThread*>& target_;
};

}  // namespace helix::dds
