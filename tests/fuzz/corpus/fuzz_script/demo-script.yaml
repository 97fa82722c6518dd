# A scripted helixd session (helixd --sim-time --script config/demo-script.yaml --ticks 20000
# --log out.csv): each request is released at its tick (1 kHz: tick 1000 = 1 s) and runs to
# completion before the next. Fields as in motion_request; angles in degrees with *_deg keys.
requests:
  # Joint-space move at half the velocity limits, from the chapter 3 start pose.
  - {tick: 0, id: 1, kind: move_joints, q_target_deg: [20, -10, 10, -100, 10, 100, 20], speed_scale: 0.5}
  # Back to the chapter 3 start pose of the cylinder tool's tip, by IK (one iteration a tick).
  - tick: 3000
    id: 2
    kind: move_pose
    ik_method: dls
    T_target:
      - [0.7071067811865476, 0.7071067811865476, 0, 0.5545]
      - [0.7071067811865476, -0.7071067811865476, 0, 0]
      - [0, 0, -1, 0.5245]
      - [0, 0, 0, 1]
  # Chapter 3 forward reach with the wall z = 0.29 (allowed side z >= 0.29), keeping the tool axis.
  - tick: 6000
    id: 3
    kind: move_point
    p_goal: [0.75, 0, 0.3]
    keep_axis: true
    walls:
      - {normal: [0, 0, 1], point: [0, 0, 0.29]}
  - {tick: 15000, id: 4, kind: stop}
