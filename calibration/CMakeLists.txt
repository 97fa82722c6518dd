# Offline calibration (seed chapter 2): registration, pivot, PA1 files, hand-eye. Dynamic sizes
# and exceptions are fine here; it shares SO(3)/SE(3) with kinematics/.
add_library(helix_calibration STATIC
  src/registration.cpp
  src/pivot.cpp
  src/text_lines.cpp
  src/pa1_files.cpp
  src/pa1.cpp
  src/hand_eye.cpp
  src/point_file.cpp)
add_library(helix::calibration ALIAS helix_calibration)
target_include_directories(helix_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(helix_calibration PUBLIC helix::kinematics helix::io)
