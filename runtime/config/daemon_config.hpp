// helixd's settings (config/helixd.yaml), loaded and checked once at start: either the whole
// file is valid, or an InputError names the file, the line and the key of the first problem.
// The file gives every setting (a missing key is refused: a file cut short never runs on
// defaults), no key twice and no unknown key; the defaults below are for code that builds a
// DaemonConfig itself (tests).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

enum class BackendKind { kSimulated, kExternal };

// The dds: section, field for field what helix::dds::DdsSettings (runtime/dds) takes; empty
// strings mean "the DDS bridge's default" (config/dds/loopback.xml, profile helix_loopback).
struct DaemonDdsSettings {
  int domain_id = 0;
  std::string profile_file;  // Fast DDS XML profile, resolved against the config's folder
  std::string profile_name;  // participant profile in that file
  std::string topic_prefix;  // e.g. "helix": topics are "<prefix>/joint_state", ...
};

// The ros2: section: what helixd shows to ROS 2 tools (runtime/dds/ros2_joint_states.hpp).
struct DaemonRos2Settings {
  bool enabled = true;
  // Put in front of the model's ROS joint names and base link (a second arm's "left_").
  std::string joint_prefix;
  // Names the controller's topics, /<controller_name>/...: ros2_control's default.
  std::string controller_name = "joint_trajectory_controller";
  double joint_states_rate_hz = 250.0;  // rt/joint_states; at most rate_hz
  // rt/<controller_name>/controller_state; at most rate_hz. JointTrajectoryController's
  // state_publish_rate default.
  double controller_state_rate_hz = 50.0;
};

struct DaemonConfig {
  std::string source;  // the file it was read from

  double rate_hz = 1000.0;
  // The loop sleeps to this much before each deadline, then spins on the clock to the deadline
  // (steady clock only): the spin absorbs the timer's wake-up latency, at the price of this
  // much busy CPU a tick. 0: sleep to the deadline itself.
  double spin_margin_us = 0.0;
  std::string robot_model_file;  // resolved against the config's folder
  std::string tool;              // "" : the model's default tool
  RobotDescription robot;        // the loaded robot model (joint count: robot.joints.size())
  BackendKind backend = BackendKind::kSimulated;

  // Simulated arm.
  double sim_lag_time_constant_s = 0.005;  // first-order lag of measured behind commanded; 0: none
  std::vector<double> sim_initial_q_rad;   // start pose (within the limits); empty: mid-range

  // Limit enforcer.
  double position_margin_rad = 0.0;   // commanded q stays this far inside the position limits
  double velocity_fraction = 1.0;     // (0, 1]: share of the model's velocity limits used
  bool use_acceleration_limits = true;  // when the model gives them
  double acceleration_fraction = 1.0;   // (0, 1]

  // Motion generation.
  double move_acceleration_rad_s2 = 5.0;  // joint-space ramps when the model gives no limit
  double completion_tolerance_rad = 1e-3;  // measured within this of the target: completed
  double settle_timeout_s = 2.0;           // after the command reached the target
  int ik_max_iterations = 2000;            // move_pose: one iteration a tick, at most this many
  int point_max_iterations = 20000;        // move_point: one QP step a tick
  int max_requests_per_tick = 4;

  // Watchdog.
  int max_consecutive_overruns = 10;
  // The loop late by this much in a row (the process stopped, the host starved it): fault.
  double max_loop_gap_s = 0.1;
  double stale_state_timeout_s = 0.05;
  // Measured q farther than this from the last command (any joint): fault, and the faulted
  // command restarts from the measured q instead of pulling the arm back to the old command.
  double tracking_error_limit_rad = 0.1;

  double status_rate_hz = 50.0;
  DaemonDdsSettings dds;
  DaemonRos2Settings ros2;

  int joint_count() const { return static_cast<int>(robot.joints.size()); }
  int64_t period_ns() const { return static_cast<int64_t>(1e9 / rate_hz + 0.5); }
  int64_t spin_margin_ns() const { return static_cast<int64_t>(spin_margin_us * 1e3 + 0.5); }
};

DaemonConfig load_daemon_config(const std::string& file);

}  // namespace helix::config
