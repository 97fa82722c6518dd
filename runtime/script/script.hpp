// Scripted sessions for --sim-time runs and tests: a YAML file with a list of motion requests,
// each released to the controller at a given tick, with the same fields as motion_request:
//
//   requests:
//     - {tick: 0, id: 1, kind: move_joints, q_target_deg: [0, -30, 0, -120, 0, 90, 45], speed_scale: 0.5}
//     - {tick: 3000, kind: move_pose, ik_method: dls, T_target: [[1,0,0,0.3], [0,-1,0,0], [0,0,-1,0.5], [0,0,0,1]]}
//     - {tick: 4500, kind: move_linear, speed_scale: 0.5, T_target: [[1,0,0,0.4], [0,-1,0,0], [0,0,-1,0.4], [0,0,0,1]]}
//     - {tick: 6000, kind: move_point, p_goal: [0.75, 0, 0.3], keep_axis: true,
//        walls: [{normal: [0, 0, 1], point: [0, 0, 0.29]}]}
//     - {tick: 9000, kind: stop}
//     - {tick: 9500, kind: execute_trajectory, file: wave.csv}   # helixctl run-trajectory's CSV
//     - {tick: 20000, kind: execute_trajectory, points: [{q_deg: [...], time_from_start: 1.5}, ...]}
//
// id defaults to the entry's position (1, 2, ...); q_target (rad) or q_target_deg; its length is
// the request's joint_count (a wrong count is the controller's to reject). execute_trajectory
// takes a trajectory CSV (config/trajectory_csv.hpp; a relative path is relative to the
// script) or `points`, each with q (rad) or q_deg and optionally dq, ddq (rad/s, rad/s^2) and
// time_from_start (s), the same fields on every point. Loading throws InputError with file,
// line and key.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "controller/controller_io.hpp"
#include "types/trajectory_payload.hpp"

namespace helix::runtime {

struct ScriptEntry {
  ScriptEntry() = default;
  ScriptEntry(uint64_t tick_, const MotionRequest& request_, std::shared_ptr<const TrajectoryPayload> trajectory_ = {})
      : tick(tick_), request(request_), trajectory(std::move(trajectory_)) {}
  uint64_t tick = 0;
  MotionRequest request;                               // its trajectory pointer is set when released
  std::shared_ptr<const TrajectoryPayload> trajectory;  // execute_trajectory's waypoints
};

std::vector<ScriptEntry> load_script(const std::string& file);

// Replies with the tick they were published at.
struct RecordedReply {
  uint64_t tick = 0;
  MotionReply reply;
};

// A ControllerIo that releases the script's requests at their ticks and records what the
// controller says. The current tick is the sequence number of the last joint_state the
// controller published (it publishes the state before taking requests). Real-time safe once
// built: the reply log is reserved up front (a full log counts drops, never grows).
class ScriptIo final : public ControllerIo {
 public:
  explicit ScriptIo(std::vector<ScriptEntry> entries, size_t reply_capacity = 0);

  bool poll_request(MotionRequest& request) override;
  void publish_reply(const MotionReply& reply) override;
  void publish_joint_state(const JointStateSample& state) override;
  void publish_joint_command(const JointCommandSample& command) override;
  void publish_status(const ControllerStatus& status) override;

  const std::vector<ScriptEntry>& entries() const { return entries_; }
  const std::vector<RecordedReply>& replies() const { return replies_; }
  const ControllerStatus& last_status() const { return last_status_; }
  const JointCommandSample& last_command() const { return last_command_; }

  // The last reply for request id (nullptr: none yet).
  const RecordedReply* final_reply(uint32_t id) const;

 private:
  std::vector<ScriptEntry> entries_;  // by tick, then file order
  size_t next_ = 0;
  uint64_t tick_ = 0;
  std::vector<RecordedReply> replies_;
  ControllerStatus last_status_{};
  JointCommandSample last_command_{};
};

}  // namespace helix::runtime
