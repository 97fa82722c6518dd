# Franka Emika Panda as in the seed document (chapter 1, Table 3.1), Product-of-Exponentials form.
# Screw axes are in the space frame at q = 0, ordered [omega; v]; the body axes are derived
# (B = Ad(M^-1) S) so this file holds one set. Lengths in metres.
name: panda

# Flange pose at q = 0 (seed chapter 1).
home:
  - [0, 1, 0, 0.088]
  - [1, 0, 0, 0]
  - [0, 0, -1, 0.926]
  - [0, 0, 0, 1]

# Acceleration and jerk limits: defaults, not the seed's (it gives velocity limits only) and not
# measured on an arm: Franka Research 3's published values (10 rad/s^2 and 5000 rad/s^3 on every
# joint). A real arm's file gives its own (config/panda-fci.yaml, config/fr3.yaml).
joint_defaults:
  acceleration_limit_rad_s2: 10
  jerk_limit_rad_s3: 5000

# origin (optional, all joints or none): a point on each axis at home, where a drawing puts
# the joint (Franka's frame origins: d1 0.333, d3 0.316, a4 0.0825, d5 0.384, a7 0.088); the
# loader checks v = -omega x origin.
joints:
  - {name: A1, omega: [0, 0, 1],  v: [0, 0, 0],          origin: [0, 0, 0.333],      position_limits_deg: [-166, 166], velocity_limit_deg_s: 150}
  - {name: A2, omega: [0, 1, 0],  v: [-0.333, 0, 0],     origin: [0, 0, 0.333],      position_limits_deg: [-101, 101], velocity_limit_deg_s: 150}
  - {name: A3, omega: [0, 0, 1],  v: [0, 0, 0],          origin: [0, 0, 0.649],      position_limits_deg: [-166, 166], velocity_limit_deg_s: 150}
  - {name: A4, omega: [0, -1, 0], v: [0.649, 0, -0.0825], origin: [0.0825, 0, 0.649], position_limits_deg: [-176, -4],  velocity_limit_deg_s: 150}
  - {name: A5, omega: [0, 0, 1],  v: [0, 0, 0],          origin: [0, 0, 1.033],      position_limits_deg: [-166, 166], velocity_limit_deg_s: 180}
  - {name: A6, omega: [0, -1, 0], v: [1.033, 0, 0],      origin: [0, 0, 1.033],      position_limits_deg: [-1, 215],   velocity_limit_deg_s: 180}
  # The seed's first table prints v7 = [0, -0.088, 0]; its screw-axis table (and -omega x q for
  # the axis through (0.088, 0, z)) gives +0.088, which is what reproduces its FK cases.
  - {name: A7, omega: [0, 0, -1], v: [0, 0.088, 0],      origin: [0.088, 0, 1.033],  position_limits_deg: [-166, 166], velocity_limit_deg_s: 180}

# Tools: offsets from the flange (xyz in metres in the flange frame, rpy_deg fixed-axis
# roll-pitch-yaw). "hand" is the chapter 3 end-effector (flange turned 45 deg about its z);
# "cylinder" is the chapter 3 tool, whose tip is 0.1 m along the flange z axis (z = 0.826 at home).
tools:
  flange: {}
  hand: {rpy_deg: [0, 0, 45]}
  cylinder: {xyz: [0, 0, 0.1], rpy_deg: [0, 0, 45]}
default_tool: flange
