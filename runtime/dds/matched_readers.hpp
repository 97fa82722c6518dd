// Which participants' endpoints a writer or reader has matched, from its on_*_matched calls.
// helixd's reply writer uses MatchedReaders to answer a request only once it can reach the
// asking client: replies are VOLATILE (a new reader gets none of the old ones: after a flood a
// helixctl would otherwise fetch the whole 16384-deep history through NACK repair, 256 samples
// a round, before its own reply), so a reply written before the writer matched the client's
// reader would never reach it. MatchedWriters tells a client how many daemons write replies,
// and helixd whether another daemon publishes its topics. Fast DDS 2.9.1's
// get_matched_subscriptions / get_matched_publications are unsupported (they return
// RETCODE_UNSUPPORTED), hence the listeners. Not real-time code: a mutex between a Fast DDS
// thread and the thread that asks.
#pragma once

#include <algorithm>
#include <atomic>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <mutex>
#include <vector>

#include "dds/pump_thread.hpp"

namespace helix::dds {

using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

// The participants behind the matched endpoints, one entry per matched endpoint.
class MatchedParticipants {
 public:
  void update(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, int count_change) {
    const GuidPrefix prefix = eprosima::fastrtps::rtps::iHandle2GUID(handle).guidPrefix;
    std::lock_guard<std::mutex> lock(mutex_);
    if (count_change > 0) {
      prefixes_.push_back(prefix);
    } else if (count_change < 0) {
      const auto it = std::find(prefixes_.begin(), prefixes_.end(), prefix);
      if (it != prefixes_.end()) prefixes_.erase(it);
    }
  }
  bool contains(const GuidPrefix& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::find(prefixes_.begin(), prefixes_.end(), participant) != prefixes_.end();
  }
  // Distinct participants other than `self` (pass a zero prefix to count all).
  int others_than(const GuidPrefix& self) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<GuidPrefix> seen;
    for (const GuidPrefix& p : prefixes_) {
      if (p != self && std::find(seen.begin(), seen.end(), p) == seen.end()) seen.push_back(p);
    }
    return static_cast<int>(seen.size());
  }

 private:
  mutable std::mutex mutex_;
  std::vector<GuidPrefix> prefixes_;
};

class MatchedReaders final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  // wake: the DDS thread to wake when a reader matches (requests may wait for it); may be null.
  explicit MatchedReaders(const std::atomic<PumpThread*>& wake) : wake_(wake) {}

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    participants_.update(status.last_subscription_handle, status.current_count_change);
    if (PumpThread* thread = wake_.load(std::memory_order_acquire)) thread->wake();
  }

  // True if a reader of the participant with this GUID prefix is matched.
  bool has_reader_of(const GuidPrefix& participant) const { return participants_.contains(participant); }

 private:
  const std::atomic<PumpThread*>& wake_;
  MatchedParticipants participants_;
};

class MatchedWriters final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    participants_.update(status.last_publication_handle, status.current_count_change);
    changes_.fetch_add(1, std::memory_order_release);
  }

  int participants_other_than(const GuidPrefix& self) const { return participants_.others_than(self); }
  // Bumped on every match change: a cheap "look again" for a thread that polls.
  uint64_t changes() const { return changes_.load(std::memory_order_acquire); }

 private:
  MatchedParticipants participants_;
  std::atomic<uint64_t> changes_{0};
};

}  // namespace helix::dds
