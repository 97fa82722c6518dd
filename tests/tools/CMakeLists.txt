find_package(EXPAT REQUIRED)
helix_add_test(test_joint_frames
  SOURCES test_joint_frames.cpp
  LIBS helix::kinematics helix::config)
# Runs the helix binary and the matplotlib script; expat checks that each SVG is well-formed XML.
helix_add_test(test_plot_command
  SOURCES test_plot_command.cpp
  LIBS EXPAT::EXPAT)
add_dependencies(test_plot_command helix)
# Runs the helix binary: `helix ik --batch` on good and bad lines.
helix_add_test(test_ik_command
  SOURCES test_ik_command.cpp)
add_dependencies(test_ik_command helix)
