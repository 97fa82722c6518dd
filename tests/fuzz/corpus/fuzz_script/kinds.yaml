requests:
  - {tick: 0, id: 5, kind: move_joints, q_target: [0, 0.1, 0, -1.5, 0, 1.5, 0], speed_scale: 0.2}
  - {tick: 1, kind: move_pose, ik_method: best, T_target: [[1,0,0,0.3],[0,-1,0,0],[0,0,-1,0.4],[0,0,0,1]]}
  - {tick: 2, kind: move_point, p_goal: [0.4, 0.1, 0.3], keep_axis: false, walls: [{normal: [0,0,1], point: [0,0,0.1]}, {normal: [1,0,0], point: [-1,0,0]}]}
  - {tick: 3, kind: hold}
  - {tick: 4, kind: recover}
  - {tick: 5, kind: stop}
