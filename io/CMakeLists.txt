# File input and output every part shares: reading a text file with its problems named
# (missing, a directory, too large), and whole-file writes that complete or leave nothing.
add_library(helix_io STATIC src/input_file.cpp src/atomic_file.cpp)
add_library(helix::io ALIAS helix_io)
target_include_directories(helix_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(helix_io PUBLIC helix::kinematics)  # helix/input_error.hpp
