# helixd's configuration (helixd.yaml, its robot model through helix::model) and the trajectory
# file of helixctl run-trajectory; its include folder (runtime/) also holds the plain data types
# (types/) and the installed-data lookup (config/data_files.hpp) the tools share.
add_library(helix_config STATIC
  config/daemon_config.cpp
  config/trajectory_csv.cpp)
add_library(helix::config ALIAS helix_config)
target_include_directories(helix_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/helix/runtime>)
target_link_libraries(helix_config PUBLIC helix::kinematics helix::planners helix::io helix::model)

# DDS bridge and generated types (helixd, helixctl, the simulated driver).
if(HELIX_BUILD_DAEMON)
  add_subdirectory(dds)
endif()

# The control daemon's core: clocks, the fixed-rate loop, the controller and its limit
# enforcer, the simulated arm, the script runner and CSV log of --sim-time runs.
add_library(helix_runtime STATIC
  clock/steady_clock.cpp
  loop/fixed_rate_loop.cpp
  controller/limit_enforcer.cpp
  controller/controller_1.cpp
  controller/controller_2.cpp
  controller/controller_3.cpp
  controller/controller_4.cpp
  controller/controller_5.cpp
  controller/controller_6.cpp
  controller/controller_7.cpp
  controller/controller_8.cpp
  backend/simulated_arm.cpp
  daemon/daemon.cpp
  script/script.cpp
  script/csv_log.cpp
  script/rotating_log_file.cpp
  script/async_csv_log.cpp)
add_library(helix::runtime ALIAS helix_runtime)
target_include_directories(helix_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/helix/runtime>)
find_package(Boost REQUIRED)  # header-only: boost::lockfree (the logging thread's queue)
find_package(Threads REQUIRED)
target_link_libraries(helix_runtime PUBLIC helix::config helix::planners helix::io Boost::headers Threads::Threads)
