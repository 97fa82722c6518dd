# Header-only: the joint count is a template parameter, so the code lives where it is instantiated.
add_library(helix_kinematics INTERFACE)
add_library(helix::kinematics ALIAS helix_kinematics)
target_include_directories(helix_kinematics INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(helix_kinematics INTERFACE Eigen3::Eigen)
# Every helix header is C++20 (std::numbers, concepts, designated initialisers): whatever links
# helix, inside this tree or through the installed package, compiles at C++20 or later.
target_compile_features(helix_kinematics INTERFACE cxx_std_20)
