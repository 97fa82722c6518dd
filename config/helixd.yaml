# helixd: the control daemon's settings. Paths are relative to this file's folder.
rate_hz: 1000                 # control loop rate
spin_margin_us: 50            # wake this early and spin to the deadline (0..half the period; 0: off).
                              # Measured on the 2-core VM: bare-loop wake-up p50 38 -> 0.4 us,
                              # p99 117 -> 48 us, for 5% of one core.
robot_model: panda.yaml       # the robot model (panda-fci.yaml: Franka's FCI limits, with acceleration)
tool: cylinder                # the chapter 3 tool: move_pose targets and move_point goals are for its tip
backend: simulated            # simulated (in-process arm) | external (a driver over DDS)

simulated_arm:
  lag_time_constant_s: 0.005  # measured q follows the command with this first-order lag
  initial_q_deg: [0, 0, 0, -90, 0, 90, 0]   # the chapter 3 start pose

limits:                       # the limit enforcer, the last stage before the arm
  position_margin_deg: 1.0    # commanded q stays this far inside the position limits
  velocity_fraction: 1.0      # share of the model's velocity limits
  use_acceleration_limits: true   # when the model gives them (panda-fci.yaml does)
  acceleration_fraction: 1.0

motion:
  move_acceleration_rad_s2: 5.0     # joint-space ramps when the model gives no acceleration limit
  completion_tolerance_rad: 0.001   # a move completes when the measured q is this close
  settle_timeout_s: 2.0
  ik_max_iterations: 2000           # move_pose: one IK iteration a tick, at most this many
  point_max_iterations: 20000       # move_point: one QP step a tick
  max_requests_per_tick: 4

watchdog:
  max_consecutive_overruns: 10      # that many late ticks in a row: fault
  max_loop_gap_s: 0.1               # the loop this late in a row (process stopped, host starved): fault
  stale_state_timeout_s: 0.05       # no joint state from the backend for this long: fault
  tracking_error_limit_rad: 0.1     # measured q this far from the command: fault (never a jump)

status_rate_hz: 50

dds:
  domain_id: 0
  topic_prefix: helix              # topics helix/joint_state, helix/motion_request, ...
  # Defaults of the DDS bridge: UDP on 127.0.0.1 only, no multicast.
  # profile_file: dds/loopback.xml
  # profile_name: helix_loopback

ros2:                              # what ROS 2 tools see (README "ROS 2")
  enabled: true                    # false: no ROS 2 topics at all
  joint_prefix: ""                 # put in front of the model's ros: names (e.g. left_)
  controller_name: joint_trajectory_controller
  joint_states_rate_hz: 250        # rt/joint_states (ROS /joint_states), at most rate_hz
  controller_state_rate_hz: 50     # rt/<controller_name>/controller_state, at most rate_hz
