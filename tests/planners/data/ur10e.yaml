# Universal Robots UR10e from its published DH parameters (d1 0.1807, a2 -0.6127, a3 -0.57155,
# d4 0.17415, d5 0.11985, d6 0.11655; alpha pi/2, 0, 0, pi/2, -pi/2, 0), as space screw axes at
# q = 0 (the DH zero): axis i is z of DH frame i-1. Limits from the datasheet (+-360 degrees;
# 120 degrees/s for base and shoulder, 180 for the others). A test model for the closed-form IK.
name: ur10e
home:
  - [1, 0, 0, -1.18425]
  - [0, 0, -1, -0.2907]
  - [0, 1, 0, 0.06085]
  - [0, 0, 0, 1]
joints:
  - {name: shoulder_pan,  omega: [0, 0, 1],  v: [0, 0, 0],               origin: [0, 0, 0],                   position_limits_deg: [-360, 360], velocity_limit_deg_s: 120}
  - {name: shoulder_lift, omega: [0, -1, 0], v: [0.1807, 0, 0],          origin: [0, 0, 0.1807],              position_limits_deg: [-360, 360], velocity_limit_deg_s: 120}
  - {name: elbow,         omega: [0, -1, 0], v: [0.1807, 0, 0.6127],     origin: [-0.6127, 0, 0.1807],        position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: wrist_1,       omega: [0, -1, 0], v: [0.1807, 0, 1.18425],    origin: [-1.18425, 0, 0.1807],       position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: wrist_2,       omega: [0, 0, -1], v: [0.17415, -1.18425, 0],  origin: [-1.18425, -0.17415, 0.1807], position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: wrist_3,       omega: [0, -1, 0], v: [0.06085, 0, 1.18425],   origin: [-1.18425, -0.17415, 0.06085], position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
tools:
  flange: {}
default_tool: flange
