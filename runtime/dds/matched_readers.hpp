// Which participants' readers a writer has matched, from its on_publication_matched calls.
// helixd's reply writer uses it to answer a request only once it can reach the asking client:
// replies are VOLATILE (a new reader gets none of the old ones: after a flood a helixctl would
// otherwise fetch the whole 16384-deep history through NACK repair, 256 samples a round, before
// its own reply), so a reply written before the writer matched the client's reader would never
// reach it. Fast DDS 2.9.1's DataWriter::get_matched_subscriptions is unsupported (it returns
// RETCODE_UNSUPPORTED), hence the listener. Not real-time code: a mutex between a Fast DDS
// thread and the DDS thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <mutex>
#include <vector>

#include "dds/pump_thread.hpp"

namespace helix::dds {

class MatchedReaders final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

  // wake: the DDS thread to wake when a reader matches (requests may wait for it); may be null.
  explicit MatchedReaders(const std::atomic<PumpThread*>& wake) : wake_(wake) {}

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    const GuidPrefix prefix = eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle).guidPrefix;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (status.current_count_change > 0) {
        prefixes_.push_back(prefix);
      } else if (status.current_count_change < 0) {
        const auto it = std::find(prefixes_.begin(), prefixes_.end(), prefix);
        if (it != prefixes_.end()) prefixes_.erase(it);
      }
    }
    if (PumpThread* thread = wake_.load(std::memory_order_acquire)) thread->wake();
  }

  // True if a reader of the participant with this GUID prefix is matched.
  bool has_reader_of(const GuidPrefix& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::find(prefixes_.begin(), prefixes_.end(), participant) != prefixes_.end();
  }

 private:
  const std::atomic<PumpThread*>& wake_;
  mutable std::mutex mutex_;
  std::vector<GuidPrefix> prefixes_;  // one entry a matched reader
};

}  // namespace helix::dds
