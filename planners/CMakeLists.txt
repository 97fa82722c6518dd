# Header-only, like kinematics: every solver is templated on the joint count.
add_library(helix_planners INTERFACE)
add_library(helix::planners ALIAS helix_planners)
target_include_directories(helix_planners INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(helix_planners INTERFACE helix::kinematics)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 at -O3 reports -Warray-bounds inside Eigen's vectorised loads on odd fixed sizes
  # (7-vectors in the QP workspace); a false positive of the same family as the ones the top
  # CMakeLists silences.
  target_compile_options(helix_planners INTERFACE -Wno-array-bounds)
endif()
