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
option(HELIX_SANITIZE_THREAD "Build with the thread sanitizer (not with HELIX_SANITIZE)" OFF)
# libFuzzer targets (tests/fuzz): needs clang; tools/fuzz.sh configures build-fuzz/ with it.
option(HELIX_FUZZ "Build the libFuzzer targets with clang, AddressSanitizer and UBSan" OFF)
# The kinematics hot path (kinematics/simd_frame.hpp, sincos.hpp) is written for vector
# registers; without AVX its four-lane columns are emulated and run about 3x slower. Turn this
# off for binaries that must run on other x86-64 CPUs than the build machine's.
option(HELIX_NATIVE_ARCH "Compile for the build machine's CPU (-march=native)" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict/-Wstringop-overflow on inlined std::string concatenation
  # (GCC bug 105329) and -Wmaybe-uninitialized inside Eigen's fixed-size SVD; noise, not findings.
  add_compile_options(-Wno-restrict -Wno-stringop-overflow -Wno-maybe-uninitialized)
endif()
if(HELIX_NATIVE_ARCH)
  # AVX-512 stays off: with it GCC 12 reports out-of-bounds packet reads inside Eigen 3.4 for
  # our odd fixed sizes (3, 6, 7) and an uninitialised operand in its intrinsics (GCC bug
  # 105593). Measured gain from it: the seven sin/cos pairs in 28 instead of 34 ns; not worth
  # silencing those warnings for. AVX2 and FMA are what the hot path is written for.
  add_compile_options(-march=native -mno-avx512f)
  # Keep the alignment of Eigen's fixed-size members at the 16 bytes of Debian's generic builds
  # of Eigen-using libraries (KDL, for the benchmarks), so structs shared with them have one
  # layout; Eigen then uses unaligned AVX loads, and simd_frame.hpp's own vectors keep their
  # natural 32 bytes. Eigen's heap alignment (EIGEN_DEFAULT_ALIGN_BYTES) stays 32 under AVX
  # all the same, so an executable that also links a generic Eigen-using library must not
  # export its own aligned_malloc (bench_ik's "double free": libkdl bound to the native copy
  # and freed its offset pointers): tools/bench builds those executables with hidden symbols.
  add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports Eigen's 256-bit packet loads on 3-vectors as out of bounds, from code
    # paths Eigen does not take for that size: a known false positive (GCC bug 106247, Eigen
    # issue 2506), the same planners/ already silences for SSE.
    add_compile_options(-Wno-array-bounds -Wno-stringop-overread)
  endif()
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Notes about how vector types are passed between functions built for different ISAs: every
  # function taking them here is inline, so there is no such boundary.
  add_compile_options(-Wno-psabi)
endif()
if(HELIX_SANITIZE AND HELIX_SANITIZE_THREAD)
  message(FATAL_ERROR "HELIX_SANITIZE and HELIX_SANITIZE_THREAD cannot be combined")
endif()
# HELIX_SANITIZER_FLAGS: the sanitizer every compile and link of the build gets; the installed
# libraries hand it on to whatever links them (cmake/helix_install.cmake).
set(HELIX_SANITIZER_FLAGS "")
if(HELIX_SANITIZE)
  set(HELIX_SANITIZER_FLAGS -fsanitize=address,undefined)
  # No recovery from UB: a finding fails the test instead of scrolling past.
  add_compile_options(${HELIX_SANITIZER_FLAGS} -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(${HELIX_SANITIZER_FLAGS})
endif()
if(HELIX_SANITIZE_THREAD)
  set(HELIX_SANITIZER_FLAGS -fsanitize=thread)
  add_compile_options(${HELIX_SANITIZER_FLAGS} -fno-omit-frame-pointer)
  add_link_options(${HELIX_SANITIZER_FLAGS})
endif()
if(HELIX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HELIX_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  # Every library is instrumented for coverage; only the targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HELIX_SANITIZE OR HELIX_SANITIZE_THREAD OR HELIX_FUZZ)
  # GCC's instrumentation brings its own false -Wmaybe-uninitialized/-Wnull-dereference
  # reports; the plain build keeps warnings as errors, the sanitizer builds look for run-time
  # findings only.
  set(HELIX_WERROR OFF CACHE BOOL "" FORCE)
endif()
if(HELIX_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# One library per concept, in layers that only include downwards (tests/layers/check_layers.py
# holds the table; docs/design.md explains it), bottom to top:
#   kinematics <- planners <- io, model <- calibration, security
#   <- runtime types (runtime/types, config, clock) <- loop, backend, controller, script
#   <- dds, daemon <- tools.
# io is file reading, atomic writing and the YAML reader; model reads robot models (helix's
# YAML through io's reader, URDF) and writes them as YAML.
add_subdirectory(kinematics)
add_subdirectory(planners)
add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(calibration)
add_subdirectory(security)
add_subdirectory(runtime)
add_subdirectory(tools)

# cmake --install, find_package(helix CONFIG), cpack -G DEB.
include(cmake/helix_install.cmake)

if(HELIX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz targets (HELIX_FUZZ) and, in every build with tests, their corpus replays.
if(HELIX_FUZZ OR HELIX_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
