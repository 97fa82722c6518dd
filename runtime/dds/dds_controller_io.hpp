// ControllerIo over DDS. The loop thread and a DDS thread meet only in lock-free
// single-producer/single-consumer queues of fixed capacity (boost::lockfree::spsc_queue):
// the loop try-pushes its samples (a full queue drops the sample and counts it) and try-pops
// requests; the DDS thread writes the samples to Fast DDS and feeds the request queue from
// the motion_request reader. Requests arriving faster than the loop takes them are rejected
// by the DDS thread ("busy, request queue full (capacity 16)"), so a flood never reaches the
// loop; the DDS thread takes them in small batches between forwarding the loop's replies, so a
// flood never starves those either. Every request taken gets its first reply either from here
// (rejected, with the reason) or from the controller (accepted, or rejected with the reason).
// Replies are volatile, so a request whose client's reply reader the reply writer has not yet
// matched waits (parked, in arrival order, at most kMatchWait) until it has: otherwise its
// replies could be written before the client can receive them. A client learns that it can be
// answered by a ping (REQUEST_PING, answered REPLY_PONG here once matched): DdsClient's
// wait_for_daemon.
//
// Topics, under the participant's prefix: joint_state, joint_command (every tick),
// controller_status, motion_reply (written here); motion_request, trajectory_request (read
// here: a trajectory's waypoints go to one of kTrajectorySlots payloads, the request to the
// loop points to it, and the slot is free again once the loop polls its next request). With ROS 2
// settings also rt/joint_states (Ros2JointStates, written from the same DDS thread),
// rt/<controller>/controller_state (Ros2ControllerState, from the same thread) and
// rt/<controller>/joint_trajectory (Ros2JointTrajectory: read into the trajectory slots as
// requests with ids from kRos2FirstRequestId up, whose refusals it counts).
//
// Request ids: a client picks its own (helixctl: random, below kRos2FirstRequestId); ids from
// kRos2FirstRequestId on are helixd's own, for ROS 2 trajectories. A client's request with such
// an id is rejected, so a reply's id alone says whose it is.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "controller/controller_io.hpp"
#include "loop/off_loop_worker.hpp"
#include "dds/bridge_queues.hpp"
#include "dds/conversions.hpp"
#include "dds/dds_participant.hpp"
#include "dds/matched_readers.hpp"
#include "dds/pump_thread.hpp"
#include "dds/ros2_controller_state.hpp"
#include "dds/ros2_joint_states.hpp"
#include "dds/ros2_joint_trajectory.hpp"

namespace helix::dds {

class DdsControllerIo final : public runtime::ControllerIo {
 public:
  // Requests taken from DDS but not yet by the loop: the bound of the queue.
  static constexpr size_t kRequestQueueCapacity = 16;
  static constexpr size_t kStreamQueueCapacity = 64;  // joint_state, joint_command
  static constexpr size_t kReplyQueueCapacity = 256;
  static constexpr size_t kStatusQueueCapacity = 8;
  // Requests from clients whose reply reader is not matched yet; while all are taken, no more
  // requests are taken from the reader (they wait in its history, in order).
  static constexpr size_t kParkedCapacity = 32;
  // How long a parked request waits for its client's reply reader before it is taken anyway
  // (a client without one, or one Fast DDS never matches, is still served).
  static constexpr std::chrono::milliseconds kMatchWait{2000};
  // Trajectories taken from DDS the loop has not yet polled past (about 51 KB each).
  static constexpr size_t kTrajectorySlots = 4;
  static constexpr uint32_t kRos2FirstRequestId = kFirstDaemonRequestId;

  // Set-up: creates the writers, the reader and the DDS thread; throws InputError. ros2:
  // publish rt/joint_states too (null: helix's own topics only).
  explicit DdsControllerIo(DdsParticipant& participant, const Ros2Settings* ros2 = nullptr);
  ~DdsControllerIo() override;
  DdsControllerIo(const DdsControllerIo&) = delete;
  DdsControllerIo& operator=(const DdsControllerIo&) = delete;

  // ControllerIo: loop thread only; real-time safe (no allocation, no lock, no I/O).
  bool poll_request(runtime::MotionRequest& request) override;
  void publish_reply(const runtime::MotionReply& reply) override;
  void publish_joint_state(const runtime::JointStateSample& state) override;
  void publish_joint_command(const runtime::JointCommandSample& command) override;
  void publish_status(const runtime::ControllerStatus& status) override;

  bool transport_fault(runtime::Reason& why) override;
  // On this bridge's own worker thread, so a trajectory's planning never delays a tick.
  bool run_off_loop(runtime::OffLoopJob& job) override { return worker_.submit(job); }

  // Any thread.
  uint64_t dropped_samples() const { return dropped_.load(std::memory_order_relaxed); }
  uint64_t rejected_requests() const { return rejected_.load(std::memory_order_relaxed); }
  uint64_t refused_requests() const { return refused_.load(std::memory_order_relaxed); }
  // Semaphore posts that woke the DDS thread (the loop's, the request listener's, its own):
  // with wakes coalesced, about one a tick on an idle daemon, not one a sample.
  uint64_t wake_posts() const { return thread_->posts(); }
  // Whether rt/joint_states is written: ROS 2 settings given and, under DDS Security, permitted.
  bool ros2_joint_states_writing() const { return ros2_joint_states_ && ros2_joint_states_->writing(); }
  // rt/joint_states samples written (0 without ROS 2 settings).
  uint64_t ros2_joint_states_written() const { return ros2_joint_states_ ? ros2_joint_states_->written() : 0; }
  // The same for rt/<controller>/controller_state.
  bool ros2_controller_state_writing() const { return ros2_controller_state_ && ros2_controller_state_->writing(); }
  uint64_t ros2_controller_state_written() const {
    return ros2_controller_state_ ? ros2_controller_state_->written() : 0;
  }
  // Whether rt/<controller>/joint_trajectory is read (ROS 2 on and, under DDS Security, permitted).
  bool ros2_joint_trajectory_reading() const { return ros2_joint_trajectory_ && ros2_joint_trajectory_->reading(); }

 private:
  template <typename T, size_t N>
  using Queue = SpscQueue<T, N>;

  // DDS thread.
  void pump();
  void forward_loop_samples();
  // Takes up to at_most requests into the loop's queue, rejecting what does not fit; true if
  // it took that many (more may be waiting).
  bool take_requests(int at_most);
  // Likewise for trajectory_request: into a free slot and the loop's queue, or rejected.
  bool take_trajectories(int at_most);
  // ROS 2's joint_trajectory likewise (left in its reader while every slot is taken).
  void take_ros2_trajectories(int at_most);
  bool trajectory_slot_free() const;
  // A wire request whose client can be answered: into the loop's queue, or rejected; a ping
  // is answered here and never reaches the loop.
  void admit(const msg::MotionRequest& wire, const GuidPrefix& client);
  void answer_ping(const msg::MotionRequest& wire, const GuidPrefix& client);
  void park(const msg::MotionRequest& wire, const GuidPrefix& client);
  bool parked_from(const GuidPrefix& client) const;
  // Admits the parked requests whose client is now matched or that waited kMatchWait.
  void release_parked();
  void reject(uint32_t request_id, const Reason& reason);
  void write_reply(const runtime::MotionReply& reply);

  DdsParticipant& participant_;
  Queue<Stamped<runtime::JointStateSample>, kStreamQueueCapacity> state_queue_;
  Queue<Stamped<runtime::JointCommandSample>, kStreamQueueCapacity> command_queue_;
  Queue<runtime::ControllerStatus, kStatusQueueCapacity> status_queue_;
  Queue<runtime::MotionReply, kReplyQueueCapacity> reply_queue_;
  Queue<runtime::MotionRequest, kRequestQueueCapacity> request_queue_;
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> rejected_{0};
  std::atomic<uint64_t> refused_{0};

  // DDS thread only: preallocated wire samples.
  msg::JointState state_msg_;
  msg::JointCommand command_msg_;
  msg::ControllerStatus status_msg_;
  msg::MotionReply reply_msg_;
  msg::MotionRequest request_msg_;
  msg::TrajectoryRequest trajectory_msg_;
  Reason slots_full_{};  // the rejection of a trajectory while every slot is taken
  // Trajectory payloads: the DDS thread fills slot (queued % kTrajectorySlots) while fewer than
  // kTrajectorySlots are unreleased; the loop releases them in order, one per poll_request
  // after the one that returned a trajectory.
  std::array<runtime::TrajectoryPayload, kTrajectorySlots> trajectory_slots_{};
  uint64_t trajectories_queued_ = 0;                // DDS thread
  std::atomic<uint64_t> trajectories_released_{0};  // written by the loop
  bool holding_trajectory_ = false;                 // loop: the last polled request had one
  Reason queue_full_{};  // the rejection of a request the loop's queue has no room for
  Reason reserved_id_{};  // the rejection of a client's request with an id of helixd's own
  struct Parked {
    msg::MotionRequest wire;
    GuidPrefix client;
    std::chrono::steady_clock::time_point since;
  };
  std::array<Parked, kParkedCapacity> parked_{};  // oldest first
  size_t parked_count_ = 0;

  std::unique_ptr<Ros2JointStates> ros2_joint_states_;  // DDS thread; null: ROS 2 off
  std::unique_ptr<Ros2ControllerState> ros2_controller_state_;  // DDS thread; null: ROS 2 off
  std::unique_ptr<Ros2JointTrajectory> ros2_joint_trajectory_;  // DDS thread; null: ROS 2 off
  uint32_t ros2_requests_ = 0;  // ROS 2 trajectories passed to the loop so far
  fdds::DataWriter* state_writer_ = nullptr;
  fdds::DataWriter* command_writer_ = nullptr;
  fdds::DataWriter* status_writer_ = nullptr;
  fdds::DataWriter* reply_writer_ = nullptr;
  fdds::DataReader* trajectory_reader_ = nullptr;
  fdds::DataReader* request_reader_ = nullptr;
  // Reads nothing: its matches are the other writers of controller_status, i.e. other daemons.
  fdds::DataReader* rival_watch_ = nullptr;
  MatchedWriters status_writers_;
  GuidPrefix self_{};
  uint64_t status_writer_changes_ = 0;  // DDS thread: the count last looked at
  std::atomic<int> other_daemons_{0};
  runtime::Reason rival_reason_{};
  std::atomic<PumpThread*> wake_target_{nullptr};  // what the listeners wake
  WakeOnData request_listener_{wake_target_};
  MatchedReaders reply_readers_{wake_target_};
  runtime::OffLoopWorker worker_;
  std::unique_ptr<PumpThread> thread_;  // last: started when everything else exists
};

}  // namespace helix::dds
