helix_add_test(test_qp_solver
  SOURCES test_qp_solver.cpp
  LIBS helix::planners)
