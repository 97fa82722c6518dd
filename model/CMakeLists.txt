# Robot models: helix's YAML model files and URDF chains read into a RobotDescription (one entry
# point, load_model in model_source.hpp, takes either), and a description written back as YAML.
# Used by helixd's configuration, the offline tool and the benchmarks.
add_library(helix_model STATIC
  src/robot_model_loader.cpp
  src/robot_model_writer.cpp
  src/urdf_model_loader.cpp
  src/model_source.cpp)
add_library(helix::model ALIAS helix_model)
target_include_directories(helix_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# URDF: liburdfdom parses, tinyxml2 gives the line numbers liburdfdom does not. io: the YAML reader.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
target_include_directories(helix_model PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(helix_model PUBLIC helix::kinematics
  PRIVATE helix::io ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
