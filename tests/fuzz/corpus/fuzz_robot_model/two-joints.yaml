name: two
home: [[1,0,0,0],[0,1,0,0],[0,0,1,1],[0,0,0,1]]
joints:
  - {name: a, omega: [0,0,1], v: [0,0,0], position_limits_rad: [-1, 1], velocity_limit_rad_s: 1, acceleration_limit_rad_s2: 2}
  - {name: b, type: prismatic, omega: [0,0,0], v: [0,0,1], position_limits_rad: [0, 0.5], velocity_limit_rad_s: 1, acceleration_limit_rad_s2: 2}
tools:
  t: {xyz: [0, 0, 0.1], rpy_deg: [0, 90, 0]}
default_tool: t
