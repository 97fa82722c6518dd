# Side-by-side benchmarks against Orocos KDL. Only these executables link KDL.
find_package(orocos_kdl REQUIRED)
find_package(benchmark REQUIRED)

add_executable(bench_ik bench_ik.cpp)
target_link_libraries(bench_ik PRIVATE helix::planners helix::config CLI11::CLI11 ${orocos_kdl_LIBRARIES})
target_include_directories(bench_ik PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(bench_ik PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")
if(HELIX_NATIVE_ARCH)
  # KDL's IK solver classes (LMA) hold Eigen members whose inline code differs between an AVX
  # build and Debian's generic one: compiled native, CartToJnt aborted with "double free or
  # corruption". This benchmark is compiled generic, like KDL, so helix's IK is timed as a
  # portable build here (bench_kinematics keeps the native build; it uses only KDL's FK and
  # Jacobian solvers, checked against helix at start).
  target_compile_options(bench_ik PRIVATE -march=x86-64 -mtune=generic)
endif()

# helixd's loop on the steady clock (a plain executable; tests/runtime runs it 2 s as a smoke test).
add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE helix::runtime CLI11::CLI11)
target_compile_definitions(bench_loop PRIVATE HELIX_DEFAULT_DAEMON_CONFIG="${PROJECT_SOURCE_DIR}/config/helixd.yaml")

add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE helix::kinematics helix::config benchmark::benchmark ${orocos_kdl_LIBRARIES})
target_include_directories(bench_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(bench_kinematics PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")

# One QP step of the chapter 3 controller (d): mean and p99.
add_executable(bench_qp_step bench_qp_step.cpp)
target_link_libraries(bench_qp_step PRIVATE helix::planners helix::config benchmark::benchmark)
target_compile_definitions(bench_qp_step PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")

