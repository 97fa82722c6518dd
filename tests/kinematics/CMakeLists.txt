helix_add_test(test_kinematics
  SOURCES test_lie_group.cpp test_forward_kinematics.cpp test_jacobian.cpp
          test_manipulability.cpp test_kinematics_allocation.cpp test_factored_chain.cpp
          test_sincos.cpp test_reach.cpp
  LIBS helix::kinematics helix::model)
helix_add_test(test_robot_model_loader
  SOURCES test_robot_model_loader.cpp
  LIBS helix::model)
# URDF models against KDL (kdl_parser on the same files). Only this test links KDL: its KDL calls
# live in kdl_urdf_reference.cpp, compiled generic like Debian's libkdl, with plain doubles at
# the interface and the executable's symbols hidden (see tools/bench/kdl_ik_runner.hpp).
find_package(orocos_kdl REQUIRED)
# kdl_parser's CMake package is catkin's and wants ROS packages around it; the library alone is enough.
find_library(HELIX_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
helix_add_test(test_urdf_against_kdl
  SOURCES test_urdf_against_kdl.cpp kdl_urdf_reference.cpp
  LIBS helix::kinematics helix::model ${orocos_kdl_LIBRARIES} ${HELIX_KDL_PARSER_LIBRARY})
target_include_directories(test_urdf_against_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})
set_target_properties(test_urdf_against_kdl PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(HELIX_NATIVE_ARCH)
  set_source_files_properties(kdl_urdf_reference.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
endif()
helix_add_test(test_urdf_model_loader
  SOURCES test_urdf_model_loader.cpp
  LIBS helix::kinematics helix::model)
