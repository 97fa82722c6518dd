find_package(EXPAT REQUIRED)
helix_add_test(test_joint_frames
  SOURCES test_joint_frames.cpp
  LIBS helix::kinematics helix::model)
# Runs the helix binary and the matplotlib script; expat checks that each SVG is well-formed XML.
helix_add_test(test_plot_command
  SOURCES test_plot_command.cpp
  LIBS EXPAT::EXPAT)
add_dependencies(test_plot_command helix)
# Runs the helix binary: `helix ik --batch` on good and bad lines.
helix_add_test(test_exit_codes SOURCES test_exit_codes.cpp)
add_dependencies(test_exit_codes helix helixd)
if(TARGET helix-sim-driver)
  add_dependencies(test_exit_codes helix-sim-driver)
endif()
helix_add_test(test_ik_command
  SOURCES test_ik_command.cpp)
add_dependencies(test_ik_command helix)
# Runs the helix binary: `helix traj` (limits, batch, one motion with its CSV and checks).
helix_add_test(test_traj_command
  SOURCES test_traj_command.cpp)
add_dependencies(test_traj_command helix)
# Smoke test: the IK benchmark (tools/bench) runs on a small count and prints its table; no
# timing is asserted. Here rather than in tools/bench because CTest only collects directories
# processed after enable_testing().
if(TARGET bench_ik)
  add_test(NAME bench_ik_smoke COMMAND bench_ik --count 100)
  set_tests_properties(bench_ik_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| helix best \\| [0-9.]+ \\|.*\\| KDL ChainIkSolverPos_LMA \\|"
    TIMEOUT 300)
endif()
# Runs the helix binary: `helix model show|import`, --model on URDF files, joint counts 1 to 8.
helix_add_test(test_model_command
  SOURCES test_model_command.cpp)
add_dependencies(test_model_command helix)
