# The offline tool `helix`: one file per subcommand, registered in helix/main.cpp.
add_executable(helix
  helix/main.cpp
  helix/cli_common.cpp
  helix/kin_command.cpp)
target_link_libraries(helix PRIVATE helix::kinematics helix::config CLI11::CLI11)
target_compile_definitions(helix PRIVATE HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")
