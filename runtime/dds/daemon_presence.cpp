#include "dds/daemon_presence.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <thread>

#include "dds/matched_readers.hpp"
#include "dds/qos.hpp"
#include "helix/msg/ControllerStatusPubSubTypes.h"

namespace helix::dds {

int other_daemons_within(DdsParticipant& participant, std::chrono::milliseconds window,
                         const runtime::StopFlag* stop) {
  MatchedWriters writers;
  fdds::DataReader* watch = participant.subscriber().create_datareader(
      &participant.topic<msg::ControllerStatusPubSubType>("controller_status"), stream_reader_qos(), &writers,
      fdds::StatusMask::subscription_matched());
  // Under DDS Security a daemon's permissions may not let it read its own status topic; then
  // the permissions, not this check, decide who may publish it.
  if (watch == nullptr) return 0;
  const GuidPrefix self = participant.participant().guid().guidPrefix;
  const auto until = std::chrono::steady_clock::now() + window;
  int others = 0;
  while ((others = writers.participants_other_than(self)) == 0 && std::chrono::steady_clock::now() < until &&
         (stop == nullptr || !stop->requested())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  watch->set_listener(nullptr);
  participant.subscriber().delete_datareader(watch);
  return others;
}

}  // namespace helix::dds
