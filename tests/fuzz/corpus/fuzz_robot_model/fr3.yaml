# Franka Research 3 with its published FCI limits ("Limits for Franka Research 3" in Franka's
# control parameter documentation): joint ranges in rad, velocities in rad/s, acceleration
# 10 rad/s^2 and jerk 5000 rad/s^3 on every joint. FR3 keeps the Panda's kinematics (the same
# Denavit-Hartenberg parameters), so the screw axes and the home pose are panda.yaml's.
#
# Not modelled: FR3's velocity limits also shrink near the ends of the joint ranges (Franka
# documents dq_max(q) = min(v_max, sqrt(2 * deceleration * (q_max - q)) - offset), libfranka
# computeUpperLimitsJointVelocity); these constant maxima hold away from them. The ranges are
# the table's; newer system images widen some of them.
name: fr3

# The FCI takes joint commands at 1 kHz (libfranka kDeltaT = 1e-3 s).
command_rate_hz: 1000

# libfranka's margins (include/franka/rate_limiting.h), the same for every Franka arm: the
# jerk-limited planners stay inside each published limit less kLimitEps = 1e-3, every velocity
# limit also less kTolNumberPacketsLost = 3 command periods at the joint's acceleration limit:
# 2.62 - 0.001 - 3 * 0.001 * 9.999 = 2.589003 rad/s for A1 (`helix traj --model config/fr3.yaml
# --limits`).
limit_margins:
  limit_eps: 1.0e-3    # kLimitEps
  lost_packets: 3      # kTolNumberPacketsLost

joint_defaults:
  acceleration_limit_rad_s2: 10
  jerk_limit_rad_s3: 5000

home:
  - [0, 1, 0, 0.088]
  - [1, 0, 0, 0]
  - [0, 0, -1, 0.926]
  - [0, 0, 0, 1]

joints:
  - {name: A1, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.7437, 2.7437],  velocity_limit_rad_s: 2.62}
  - {name: A2, omega: [0, 1, 0],  v: [-0.333, 0, 0],      position_limits_rad: [-1.7837, 1.7837],  velocity_limit_rad_s: 2.62}
  - {name: A3, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.9007, 2.9007],  velocity_limit_rad_s: 2.62}
  - {name: A4, omega: [0, -1, 0], v: [0.649, 0, -0.0825], position_limits_rad: [-3.0421, -0.1518], velocity_limit_rad_s: 2.62}
  - {name: A5, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8065, 2.8065],  velocity_limit_rad_s: 5.26}
  - {name: A6, omega: [0, -1, 0], v: [1.033, 0, 0],       position_limits_rad: [0.5445, 4.5169],   velocity_limit_rad_s: 4.18}
  - {name: A7, omega: [0, 0, -1], v: [0, 0.088, 0],       position_limits_rad: [-3.0159, 3.0159],  velocity_limit_rad_s: 5.26}

tools:
  flange: {}
  hand: {rpy_deg: [0, 0, 45]}
  cylinder: {xyz: [0, 0, 0.1], rpy_deg: [0, 0, 45]}
default_tool: flange
