# The Franka Emika Panda with Franka's published FCI limits (position in rad, velocity in
# rad/s, acceleration in rad/s^2), for the limit enforcer's acceleration option. Kinematics
# identical to panda.yaml (seed chapter 1, Table 3.1), Product-of-Exponentials form, [omega; v].
name: panda-fci

home:
  - [0, 1, 0, 0.088]
  - [1, 0, 0, 0]
  - [0, 0, -1, 0.926]
  - [0, 0, 0, 1]

joints:
  - {name: A1, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 15}
  - {name: A2, omega: [0, 1, 0],  v: [-0.333, 0, 0],      position_limits_rad: [-1.7628, 1.7628], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 7.5}
  - {name: A3, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 10}
  - {name: A4, omega: [0, -1, 0], v: [0.649, 0, -0.0825], position_limits_rad: [-3.0718, -0.0698], velocity_limit_rad_s: 2.175, acceleration_limit_rad_s2: 12.5}
  - {name: A5, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.61,  acceleration_limit_rad_s2: 15}
  - {name: A6, omega: [0, -1, 0], v: [1.033, 0, 0],       position_limits_rad: [-0.0175, 3.7525], velocity_limit_rad_s: 2.61,  acceleration_limit_rad_s2: 20}
  - {name: A7, omega: [0, 0, -1], v: [0, 0.088, 0],       position_limits_rad: [-2.8973, 2.8973], velocity_limit_rad_s: 2.61,  acceleration_limit_rad_s2: 20}

tools:
  flange: {}
  hand: {rpy_deg: [0, 0, 45]}
  cylinder: {xyz: [0, 0, 0.1], rpy_deg: [0, 0, 45]}
default_tool: flange
