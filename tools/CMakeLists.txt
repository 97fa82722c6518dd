# The exit-status table of every tool (0 done, 1 refused/failed, 2 bad input, 3 no daemon) and
# CLI11's errors mapped onto it: tools/common/cli_exit.hpp, header-only.
add_library(helix_cli_exit INTERFACE)
add_library(helix::cli_exit ALIAS helix_cli_exit)
target_include_directories(helix_cli_exit INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helix_cli_exit INTERFACE helix::kinematics CLI11::CLI11)

# The offline tool `helix`: one file per subcommand, registered in helix/main.cpp.
add_executable(helix
  helix/main.cpp
  helix/cli_common.cpp
  helix/kin_command.cpp
  helix/reach_command.cpp
  helix/ik_command.cpp
  helix/calib_command.cpp
  helix/plot_command.cpp
  helix/security_command.cpp
  helix/traj_command.cpp
  helix/traj_csv.cpp
  helix/trace_csv.cpp)
target_link_libraries(helix PRIVATE helix::kinematics helix::planners helix::calibration helix::config
  helix::security helix::cli_exit)
target_compile_definitions(helix PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml"
  HELIX_DEFAULT_DDS_PROFILE="${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
# Plots: the C++ side computes, this matplotlib script draws. Debian's python3 has
# python3-matplotlib; a python3 earlier on PATH (pyenv) may not, hence the absolute path.
set(HELIX_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with matplotlib for helix plot")
target_compile_definitions(helix PRIVATE
  HELIX_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/helix_plot.py"
  HELIX_PLOT_PYTHON="${HELIX_PLOT_PYTHON}")

# helixd, the control daemon; without DDS it still runs --sim-time scripts.
add_executable(helixd helixd/main.cpp)
target_link_libraries(helixd PRIVATE helix::runtime helix::cli_exit)
target_compile_definitions(helixd PRIVATE HELIX_DEFAULT_DAEMON_CONFIG="${PROJECT_SOURCE_DIR}/config/helixd.yaml")
if(TARGET helix_dds)
  target_link_libraries(helixd PRIVATE helix::dds)
  target_compile_definitions(helixd PRIVATE HELIX_HAVE_DDS=1)
endif()

# helixd's DDS clients: helixctl and the simulated external arm driver.
if(HELIX_BUILD_DAEMON)
  add_executable(helixctl helixctl/main.cpp)
  target_link_libraries(helixctl PRIVATE helix::dds helix::cli_exit Eigen3::Eigen)
  add_executable(helix-sim-driver helix-sim-driver/main.cpp)
  target_link_libraries(helix-sim-driver PRIVATE helix::dds helix::cli_exit)
  if(HELIX_BUILD_BENCHMARKS)
    # A plain executable (not Google Benchmark): it measures a running daemon's stream.
    add_executable(bench_dds_latency bench/bench_dds_latency.cpp)
    target_link_libraries(bench_dds_latency PRIVATE helix::dds CLI11::CLI11)
    target_compile_definitions(bench_dds_latency PRIVATE
      HELIX_BIN_DIR="${CMAKE_BINARY_DIR}/bin" HELIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

# Side-by-side benchmarks (Google Benchmark, Orocos KDL): tools/bench.
if(HELIX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
