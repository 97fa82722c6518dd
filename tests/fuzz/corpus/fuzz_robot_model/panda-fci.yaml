# The Franka Emika Panda with Franka's published FCI limits (position in rad, velocity in
# rad/s, acceleration in rad/s^2, jerk in rad/s^3: "Limits for Panda" in Franka's control
# parameter documentation, the same numbers as libfranka's include/franka/rate_limiting.h
# before its margins), for the jerk-limited planners and the limit enforcer. Kinematics
# identical to panda.yaml (seed chapter 1, Table 3.1), Product-of-Exponentials form, [omega; v].
name: panda-fci

# The FCI takes joint commands at 1 kHz (libfranka kDeltaT = 1e-3 s).
command_rate_hz: 1000

# libfranka's margins (include/franka/rate_limiting.h): it checks and
# limits the rate of commands against each published limit less kLimitEps = 1e-3, and every
# velocity limit also less kTolNumberPacketsLost = 3 command periods at the joint's
# acceleration limit (the arm carries a lost command on at constant acceleration). The
# jerk-limited planners stay inside the limits less both, e.g. for A1 2.175 - 0.001 - 3 * 0.001 *
# 14.999 = 2.129003 rad/s, 14.999 rad/s^2, 7499.999 rad/s^3 (`helix traj --model ... --limits`);
# the limits below stay the published ones, which the arm checks against.
limit_margins:
  limit_eps: 1.0e-3    # kLimitEps
  lost_packets: 3      # kTolNumberPacketsLost

home:
  - [0, 1, 0, 0.088]
  - [1, 0, 0, 0]
  - [0, 0, -1, 0.926]
  - [0, 0, 0, 1]

joints:
  - {name: A1, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 15, jerk_limit_rad_s3: 7500}
  - {name: A2, omega: [0, 1, 0],  v: [-0.333, 0, 0],      position_limits_rad: [-1.7628, 1.7628], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 7.5, jerk_limit_rad_s3: 3750}
  - {name: A3, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 10, jerk_limit_rad_s3: 5000}
  - {name: A4, omega: [0, -1, 0], v: [0.649, 0, -0.0825], position_limits_rad: [-3.0718, -0.0698], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 12.5, jerk_limit_rad_s3: 6250}
  - {name: A5, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.61,  acceleration_limit_rad_s2: 15, jerk_limit_rad_s3: 7500}
  - {name: A6, omega: [0, -1, 0], v: [1.033, 0, 0],       position_limits_rad: [-0.0175, 3.7525], velocity_limit_rad_s: 2.61,  acceleration_limit_rad_s2: 20, jerk_limit_rad_s3: 10000}
  - {name: A7, omega: [0, 0, -1], v: [0, 0.088, 0],       position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.61,  acceleration_limit_rad_s2: 20, jerk_limit_rad_s3: 10000}

tools:
  flange: {}
  hand: {rpy_deg: [0, 0, 45]}
  cylinder: {xyz: [0, 0, 0.1], rpy_deg: [0, 0, 45]}
default_tool: flange
