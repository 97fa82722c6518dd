# DDS bridge and daemon-over-DDS tests (need Fast DDS: HELIX_BUILD_DAEMON).
if(HELIX_BUILD_DAEMON)
  helix_add_test(dds_bridge_test SOURCES dds_bridge_test.cpp LIBS helix::dds)
  if(TARGET helixd)
    # helixd, helixctl and helix-sim-driver run as processes from HELIX_BIN_DIR.
    helix_add_test(dds_daemon_test SOURCES dds_daemon_test.cpp LIBS helix::dds helix::config)
    add_dependencies(dds_daemon_test helixd helixctl helix-sim-driver)
    helix_add_test(dds_daemon_alloc_test SOURCES dds_daemon_alloc_test.cpp
      LIBS helix::dds helix::runtime)
  endif()
endif()

# The control daemon's core: deterministic loop tests on the simulated clock.
helix_add_test(runtime_core_test
  SOURCES latency_histogram_test.cpp fixed_rate_loop_test.cpp limit_enforcer_test.cpp daemon_config_test.cpp
  LIBS helix::runtime)
helix_add_test(controller_test SOURCES controller_test.cpp controller_signal_test.cpp script_test.cpp LIBS helix::runtime)
add_dependencies(controller_test helixd)
if(TARGET bench_loop)
  add_test(NAME bench_loop_smoke COMMAND bench_loop --seconds 2)
endif()
