helix_add_test(test_kinematics
  SOURCES test_lie_group.cpp test_forward_kinematics.cpp test_jacobian.cpp
          test_manipulability.cpp test_kinematics_allocation.cpp test_factored_chain.cpp
          test_sincos.cpp test_reach.cpp
  LIBS helix::kinematics helix::config)
helix_add_test(test_robot_model_loader
  SOURCES test_robot_model_loader.cpp
  LIBS helix::config)
