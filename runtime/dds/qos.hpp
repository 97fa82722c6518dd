// The QoS of every helix topic, in one place so helixd and its clients always match:
// per-tick streams (joint_state, joint_command) and controller_status BEST_EFFORT / KEEP_LAST;
// motion requests RELIABLE / KEEP_ALL with bounded histories, so a request is never
// overwritten unread and a client that outruns the daemon blocks (at most its
// max_blocking_time) and then gets an error; motion replies RELIABLE / KEEP_LAST with deep
// histories, so the daemon never waits for a slow client. Data sharing is off so all traffic
// is the profile's UDP on 127.0.0.1 (one transport to reason about and to check).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace helix::dds {

namespace fdds = eprosima::fastdds::dds;

// Requests one client may have written that the daemon has not yet acknowledged; a write
// beyond that blocks for kRequestBlockingTime, then fails (DdsClient: kQueueFull).
inline constexpr int kRequestWriterHistory = 1024;
// Replies the daemon keeps for readers that lag (a reliable writer repairs from its history).
// 4096 lost replies to a CPU-starved client under a sustained flood (2 x 20000 requests) on
// the loaded 2-core build machine; 16384 (a few MB) did not in the runs that followed. The
// history is volatile: a reader that matches later gets none of it.
inline constexpr int kReplyHistoryDepth = 16384;
// A client's unread replies (every client's replies arrive at every client that sent a
// request); twice the daemon's history.
inline constexpr int kReplyReaderHistory = 2 * kReplyHistoryDepth;

// joint_state, joint_command, controller_status: the newest sample is the only one that matters.
fdds::DataWriterQos stream_writer_qos();
// depth > 1 for consumers that must see every sample (gap counting, latency benchmark).
fdds::DataReaderQos stream_reader_qos(int depth = 1);

// motion_request: reliable, every sample kept until the daemon has taken it (flow control
// slows a flooding client down and then fails its write instead of dropping its requests).
fdds::DataWriterQos request_writer_qos();
fdds::DataReaderQos request_reader_qos();

// trajectory_request: as motion_request, with a short history (its samples are up to 51 KB).
inline constexpr int kTrajectoryHistory = 8;
fdds::DataWriterQos trajectory_writer_qos();
fdds::DataReaderQos trajectory_reader_qos();

// motion_reply: reliable and volatile (helixd answers a request only once it has matched the
// client's reply reader, see DdsControllerIo); KEEP_LAST kReplyHistoryDepth / kReplyReaderHistory.
fdds::DataWriterQos reply_writer_qos();
fdds::DataReaderQos reply_reader_qos();

// ROS 2 topics (rt/...): ROS 2's default QoS profile (rmw_qos_profile_default: RELIABLE,
// VOLATILE, KEEP_LAST 10), so every ROS 2 subscriber on its defaults matches; a reliable
// KEEP_LAST writer overwrites its oldest sample rather than wait for a slow reader.
inline constexpr int kRos2DefaultDepth = 10;
fdds::DataWriterQos ros2_default_writer_qos();
fdds::DataReaderQos ros2_default_reader_qos();

}  // namespace helix::dds
