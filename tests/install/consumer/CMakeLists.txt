# A program built against an installed helix, as a user would: FK of the Panda.
cmake_minimum_required(VERSION 3.22)
project(helix_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(helix CONFIG REQUIRED)
add_executable(panda_fk main.cpp)
# Five of the exported libraries, so that each one's exported interface is exercised (the model
# loader is helix::model's).
target_link_libraries(panda_fk PRIVATE helix::kinematics helix::planners helix::model helix::calibration
  helix::runtime)
target_compile_definitions(panda_fk PRIVATE PANDA_MODEL="${HELIX_DATA_DIR}/config/panda.yaml")
