# Universal Robots UR5e from its published DH parameters (d1 0.1625, a2 -0.425, a3 -0.3922,
# d4 0.1333, d5 0.0997, d6 0.0996; alpha pi/2, 0, 0, pi/2, -pi/2, 0), as space screw axes at
# q = 0 (the DH zero): axis i is z of DH frame i-1. Limits from the datasheet (+-360 degrees,
# 180 degrees/s). A test model for the closed-form IK.
name: ur5e
home:
  - [1, 0, 0, -0.8172]
  - [0, 0, -1, -0.2329]
  - [0, 1, 0, 0.0628]
  - [0, 0, 0, 1]
joints:
  - {name: shoulder_pan,  omega: [0, 0, 1],  v: [0, 0, 0],              origin: [0, 0, 0],                position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: shoulder_lift, omega: [0, -1, 0], v: [0.1625, 0, 0],         origin: [0, 0, 0.1625],           position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: elbow,         omega: [0, -1, 0], v: [0.1625, 0, 0.425],     origin: [-0.425, 0, 0.1625],      position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: wrist_1,       omega: [0, -1, 0], v: [0.1625, 0, 0.8172],    origin: [-0.8172, 0, 0.1625],     position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: wrist_2,       omega: [0, 0, -1], v: [0.1333, -0.8172, 0],   origin: [-0.8172, -0.1333, 0.1625], position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
  - {name: wrist_3,       omega: [0, -1, 0], v: [0.0628, 0, 0.8172],    origin: [-0.8172, -0.1333, 0.0628], position_limits_deg: [-360, 360], velocity_limit_deg_s: 180}
tools:
  flange: {}
default_tool: flange
