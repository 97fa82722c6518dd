# DDS bridge and daemon-over-DDS tests (need Fast DDS: HELIX_BUILD_DAEMON).
if(HELIX_BUILD_DAEMON)
  helix_add_test(dds_bridge_test SOURCES test_dds_bridge.cpp test_request_kinds.cpp LIBS helix::dds)
  helix_add_test(ros2_dds_test SOURCES test_ros2_dds.cpp LIBS helix::dds helix::config)
  if(TARGET helixd)
    # helixd, helixctl and helix-sim-driver run as processes from HELIX_BIN_DIR.
    helix_add_test(dds_daemon_test SOURCES test_dds_daemon.cpp LIBS helix::dds helix::config)
    add_dependencies(dds_daemon_test helixd helixctl helix-sim-driver)
    helix_add_test(dds_daemon_alloc_test SOURCES test_dds_daemon_alloc.cpp
      LIBS helix::dds helix::runtime)
  endif()
endif()

# The control daemon's core: deterministic loop tests on the simulated clock.
helix_add_test(runtime_core_test
  SOURCES test_latency_histogram.cpp test_fixed_rate_loop.cpp test_limit_enforcer.cpp test_daemon_config.cpp
    test_ros2_config.cpp
  LIBS helix::runtime)
helix_add_test(controller_test SOURCES test_controller.cpp test_controller_signals.cpp test_controller_trajectory.cpp test_controller_linear.cpp test_jerk_brake.cpp test_script.cpp LIBS helix::runtime)
# URDF arms (tests/urdf) in helixd: the daemon config and sim-time sessions on 4, 6 and 7 joints.
helix_add_test(urdf_arm_test SOURCES test_urdf_arm.cpp LIBS helix::runtime)
add_dependencies(controller_test helixd)
# The logs when writes fail, rotation, atomic --sim-time logs (helixd as a process too).
helix_add_test(log_file_test SOURCES test_log_file.cpp LIBS helix::runtime)
add_dependencies(log_file_test helixd)
if(TARGET bench_loop)
  add_test(NAME bench_loop_smoke COMMAND bench_loop --seconds 2)
endif()
# The trajectory file of helixctl run-trajectory (runtime/config/trajectory_csv).
helix_add_test(trajectory_csv_test SOURCES test_trajectory_csv.cpp LIBS helix::config)
# The demo script's log, byte for byte (tests/runtime/demo_log.sha256).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME demo_log_unchanged
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/demo_log_hash.py
    --helixd $<TARGET_FILE:helixd> --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(demo_log_unchanged PROPERTIES TIMEOUT 600)
