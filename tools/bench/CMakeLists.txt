# Side-by-side benchmarks against Orocos KDL. Only these executables link KDL.
find_package(orocos_kdl REQUIRED)
find_package(benchmark REQUIRED)

# helix's IK (bench_ik.cpp) in the project's build; KDL's (kdl_ik_runner.cpp, the only file that
# includes KDL headers, plain doubles at its interface) in Debian's generic one.
add_executable(bench_ik bench_ik.cpp kdl_ik_runner.cpp)
target_link_libraries(bench_ik PRIVATE helix::planners helix::model CLI11::CLI11 ${orocos_kdl_LIBRARIES})
target_include_directories(bench_ik PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(bench_ik PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")
# Hidden: the executable must not export its own (native) copies of Eigen's out-of-line functions,
# or libkdl's calls bind to them instead of libkdl's (see bench_ik.cpp: aligned_malloc).
set_target_properties(bench_ik PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(HELIX_NATIVE_ARCH)
  # Appended after the target's flags, so this -march wins.
  set_source_files_properties(kdl_ik_runner.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
endif()

# helixd's loop on the steady clock (a plain executable; tests/runtime runs it 2 s as a smoke test).
add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE helix::runtime CLI11::CLI11)
target_compile_definitions(bench_loop PRIVATE HELIX_DEFAULT_DAEMON_CONFIG="${PROJECT_SOURCE_DIR}/config/helixd.yaml")

add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE helix::kinematics helix::model benchmark::benchmark ${orocos_kdl_LIBRARIES})
target_include_directories(bench_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(bench_kinematics PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")
# Hidden for the same reason as bench_ik: libkdl must keep its own copies of Eigen's functions.
set_target_properties(bench_kinematics PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# One QP step of the chapter 3 controller (d): mean and p99.
add_executable(bench_qp_step bench_qp_step.cpp)
target_link_libraries(bench_qp_step PRIVATE helix::planners helix::model benchmark::benchmark)
target_compile_definitions(bench_qp_step PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")


# The jerk-limited trajectory generator: a 7-joint calculation (mean, p99), a per-tick sample,
# a plan every tick. No KDL peer (KDL has no jerk-limited online generator).
add_executable(bench_otg bench_otg.cpp)
target_link_libraries(bench_otg PRIVATE helix::planners helix::model benchmark::benchmark)
target_compile_definitions(bench_otg PRIVATE HELIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Waypoint trajectories and the straight line: a tick's sample (p50, p99, max) and the set-up
# (an untimed 256-waypoint plan, its check). No KDL peer.
add_executable(bench_trajectory bench_trajectory.cpp)
target_link_libraries(bench_trajectory PRIVATE helix::planners helix::model benchmark::benchmark)
target_compile_definitions(bench_trajectory PRIVATE HELIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
