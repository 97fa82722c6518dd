# Franka Research 3: the Panda's kinematics (config/panda.yaml) with the FR3 joint position
# limits Franka publishes (rad); joint 6's range exceeds pi and joint 4 stops short of both
# elbow extremes. A test model for the closed-form IK.
name: fr3
home:
  - [0, 1, 0, 0.088]
  - [1, 0, 0, 0]
  - [0, 0, -1, 0.926]
  - [0, 0, 0, 1]
joints:
  - {name: A1, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.7437, 2.7437], velocity_limit_rad_s: 2.62}
  - {name: A2, omega: [0, 1, 0],  v: [-0.333, 0, 0],      position_limits_rad: [-1.7837, 1.7837], velocity_limit_rad_s: 2.62}
  - {name: A3, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.9007, 2.9007], velocity_limit_rad_s: 2.62}
  - {name: A4, omega: [0, -1, 0], v: [0.649, 0, -0.0825], position_limits_rad: [-3.0421, -0.1518], velocity_limit_rad_s: 2.62}
  - {name: A5, omega: [0, 0, 1],  v: [0, 0, 0],           position_limits_rad: [-2.8065, 2.8065], velocity_limit_rad_s: 5.26}
  - {name: A6, omega: [0, -1, 0], v: [1.033, 0, 0],       position_limits_rad: [0.5445, 4.5169],  velocity_limit_rad_s: 4.18}
  - {name: A7, omega: [0, 0, -1], v: [0, 0.088, 0],       position_limits_rad: [-3.0159, 3.0159], velocity_limit_rad_s: 5.26}
tools:
  flange: {}
  hand: {xyz: [0, 0, 0.1034], rpy_deg: [0, 0, -45]}
default_tool: flange
