# File input and output every part shares: reading a text file with its problems named
# (missing, a directory, too large), whole-file writes that complete or leave nothing, and the
# checked YAML reader (each failure names the file, line and key path).
add_library(helix_io STATIC src/input_file.cpp src/atomic_file.cpp src/yaml_reader.cpp)
add_library(helix::io ALIAS helix_io)
target_include_directories(helix_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(helix_io PUBLIC helix::kinematics yaml-cpp)  # helix/input_error.hpp; yaml_reader.hpp
