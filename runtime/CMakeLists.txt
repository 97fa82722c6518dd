# Configuration loading (YAML): used by helixd and by the offline tool.
add_library(helix_config STATIC
  config/yaml_reader.cpp
  config/robot_model_loader.cpp)
add_library(helix::config ALIAS helix_config)
target_include_directories(helix_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helix_config PUBLIC helix::kinematics yaml-cpp)

# DDS bridge and generated types (helixd, helixctl, the simulated driver).
if(HELIX_BUILD_DAEMON)
  add_subdirectory(dds)
endif()
