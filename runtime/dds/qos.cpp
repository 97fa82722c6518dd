#include "dds/qos.hpp"

#include <algorithm>
#include <type_traits>

namespace helix::dds {

namespace {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::MemoryManagementPolicy_t;
using eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
using eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;

// A sample a full KEEP_ALL reader refused is up to the writer's repair: under a sustained flood
// Fast DDS 2.9.1 delivered such requests later, but to a stalled reader it never did
// (tests/runtime/test_dds_bridge.cpp). So this history is deep enough that only a pump stalled
// for seconds fills it, and helixd reports each refusal (refused_requests in the status).
constexpr int kRequestReaderHistory = 16 * kRequestWriterHistory;
// A reliable writer repairs losses (and frees its history) only after a heartbeat; Fast DDS's
// default period of 3 s stalls a client for seconds when a reader's history was full.
const Duration_t kHeartbeatPeriod{0, 20000000};
// How long write() may block on a full KEEP_ALL history before it fails.
const Duration_t kRequestBlockingTime{1, 0};  // a client: helixctl reports the failure
// Fast DDS's default for samples allocated up front; never above the history's bound.
constexpr int kAllocatedSamples = 100;

// The shape every helix endpoint shares: reliability, durability and a history bounded by
// `samples` (the KEEP_LAST depth, or the KEEP_ALL max_samples), one instance (the types have
// no key), no data sharing; a reliable writer's heartbeat and blocking time.
struct Shape {
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  fdds::HistoryQosPolicyKind history;
  int samples;
  MemoryManagementPolicy_t memory;
  Duration_t max_blocking_time{};  // writers, RELIABLE only
};

template <typename Qos>
Qos make_qos(Qos qos, const Shape& shape) {
  qos.reliability().kind = shape.reliability;
  qos.durability().kind = shape.durability;
  qos.history().kind = shape.history;
  qos.history().depth = shape.samples;
  qos.resource_limits().max_samples = shape.samples;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = shape.samples;
  qos.resource_limits().allocated_samples = std::min(shape.samples, kAllocatedSamples);
  qos.endpoint().history_memory_policy = shape.memory;
  qos.data_sharing().off();
  if constexpr (std::is_same_v<Qos, fdds::DataWriterQos>) {
    if (shape.reliability == fdds::RELIABLE_RELIABILITY_QOS) {
      qos.reliability().max_blocking_time = shape.max_blocking_time;
      qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
    }
  }
  return qos;
}

Shape stream_shape(int depth) {
  return {fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS,
          depth, PREALLOCATED_MEMORY_MODE};  // bounded types
}

Shape request_shape(int samples) {
  return {fdds::RELIABLE_RELIABILITY_QOS,
          fdds::VOLATILE_DURABILITY_QOS,
          fdds::KEEP_ALL_HISTORY_QOS,
          samples,
          PREALLOCATED_WITH_REALLOC_MEMORY_MODE,
          kRequestBlockingTime};
}

// KEEP_LAST, not KEEP_ALL: a KEEP_ALL writer would block the daemon's DDS thread (and so the
// loop's replies to everyone) on the slowest client, and a full KEEP_ALL reader loses what it
// refuses anyway. With these depths a client loses a reply only if it falls thousands behind.
// VOLATILE: a new client needs none of the replies written before it came (after a flood,
// fetching the 16384 of them through NACK repair took 1.6-1.7 s before its own reply); helixd
// answers a request only once its reply writer has matched the client's reader
// (DdsControllerIo), which is what transient-local used to cover.
Shape reply_shape(int samples) {
  return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS,
          samples, PREALLOCATED_WITH_REALLOC_MEMORY_MODE};  // the reason is a string
}

// Unbounded types (strings, sequences): samples grow as needed.
Shape ros2_default_shape() {
  return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS,
          kRos2DefaultDepth, PREALLOCATED_WITH_REALLOC_MEMORY_MODE};
}

}  // namespace

fdds::DataWriterQos stream_writer_qos() { return make_qos(fdds::DATAWRITER_QOS_DEFAULT, stream_shape(1)); }

fdds::DataReaderQos stream_reader_qos(int depth) {
  return make_qos(fdds::DATAREADER_QOS_DEFAULT, stream_shape(depth));
}

fdds::DataWriterQos request_writer_qos() {
  return make_qos(fdds::DATAWRITER_QOS_DEFAULT, request_shape(kRequestWriterHistory));
}

fdds::DataReaderQos request_reader_qos() {
  return make_qos(fdds::DATAREADER_QOS_DEFAULT, request_shape(kRequestReaderHistory));
}

fdds::DataWriterQos trajectory_writer_qos() {
  return make_qos(fdds::DATAWRITER_QOS_DEFAULT, request_shape(kTrajectoryHistory));
}

fdds::DataReaderQos trajectory_reader_qos() {
  return make_qos(fdds::DATAREADER_QOS_DEFAULT, request_shape(kTrajectoryHistory));
}

fdds::DataWriterQos reply_writer_qos() {
  return make_qos(fdds::DATAWRITER_QOS_DEFAULT, reply_shape(kReplyHistoryDepth));
}

fdds::DataReaderQos reply_reader_qos() {
  return make_qos(fdds::DATAREADER_QOS_DEFAULT, reply_shape(kReplyReaderHistory));
}

fdds::DataWriterQos ros2_default_writer_qos() {
  return make_qos(fdds::DATAWRITER_QOS_DEFAULT, ros2_default_shape());
}

fdds::DataReaderQos ros2_default_reader_qos() {
  return make_qos(fdds::DATAREADER_QOS_DEFAULT, ros2_default_shape());
}

}  // namespace helix::dds
