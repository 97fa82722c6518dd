helix_add_test(test_qp_solver
  SOURCES test_qp_solver.cpp test_box_qp.cpp
  LIBS helix::planners)
helix_add_test(test_tool_tip_controller
  SOURCES test_tool_tip_controller.cpp
  LIBS helix::planners helix::model)

helix_add_test(test_ik_solvers
  SOURCES test_ik_solvers.cpp
  LIBS helix::planners helix::model)
# Runs the helix binary (HELIX_BIN_DIR).
helix_add_test(test_reach_command
  SOURCES test_reach_command.cpp)
add_dependencies(test_reach_command helix)
helix_add_test(test_ik_analytic
  SOURCES test_ik_analytic.cpp
  LIBS helix::planners helix::model)
helix_add_test(test_jerk_limited_trajectory
  SOURCES test_jerk_limited_trajectory.cpp
  LIBS helix::planners helix::model)
helix_add_test(test_franka_signal_check
  SOURCES test_franka_signal_check.cpp
  LIBS helix::planners helix::model)
helix_add_test(test_joint_trajectory
  SOURCES test_joint_trajectory.cpp
  LIBS helix::planners helix::model)
helix_add_test(test_linear_path
  SOURCES test_linear_path.cpp
  LIBS helix::planners)
