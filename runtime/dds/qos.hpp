// The QoS of every helix topic, in one place so helixd and its clients always match:
// per-tick streams (joint_state, joint_command) and controller_status BEST_EFFORT / KEEP_LAST,
// motion requests and replies RELIABLE. Data sharing is off so all traffic is the profile's
// UDP on 127.0.0.1 (one transport to reason about and to check).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace helix::dds {

namespace fdds = eprosima::fastdds::dds;

// Replies the daemon keeps for readers that match late (helixctl may send its request before
// the daemon's reply writer has discovered helixctl's reader).
inline constexpr int kReplyHistoryDepth = 1024;

// joint_state, joint_command, controller_status: the newest sample is the only one that matters.
fdds::DataWriterQos stream_writer_qos();
// depth > 1 for consumers that must see every sample (gap counting, latency benchmark).
fdds::DataReaderQos stream_reader_qos(int depth = 1);

// motion_request: reliable, every sample kept until the daemon has taken it (flow control
// slows a flooding client down instead of dropping its requests silently).
fdds::DataWriterQos request_writer_qos();
fdds::DataReaderQos request_reader_qos();

// motion_reply: reliable and transient-local, so a client that matched late still gets its
// reply.
fdds::DataWriterQos reply_writer_qos();
fdds::DataReaderQos reply_reader_qos();

}  // namespace helix::dds
