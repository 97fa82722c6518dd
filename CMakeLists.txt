cmake_minimum_required(VERSION 3.22)
project(helix VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HELIX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HELIX_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark and Orocos KDL)" ON)
option(HELIX_BUILD_DAEMON "Build helixd/helixctl (needs Fast DDS and fastddsgen)" ON)
option(HELIX_WERROR "Treat warnings as errors" ON)
option(HELIX_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict/-Wstringop-overflow on inlined std::string concatenation
  # (GCC bug 105329) and -Wmaybe-uninitialized inside Eigen's fixed-size SVD; noise, not findings.
  add_compile_options(-Wno-restrict -Wno-stringop-overflow -Wno-maybe-uninitialized)
endif()
if(HELIX_WERROR)
  add_compile_options(-Werror)
endif()
if(HELIX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# One library per concept; dependencies flow kinematics <- planners <- runtime, kinematics <- calibration.
add_subdirectory(kinematics)
add_subdirectory(planners)
add_subdirectory(calibration)
add_subdirectory(runtime)
add_subdirectory(tools)

if(HELIX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
