# A program built against an installed helix, as a user would: FK of the Panda.
cmake_minimum_required(VERSION 3.22)
project(helix_consumer LANGUAGES CXX)
# C++17, as ROS 2 Humble's packages default to: the exported targets require C++20 themselves
# (cxx_std_20 on helix::kinematics), so CMake builds this program at C++20 all the same.
set(CMAKE_CXX_STANDARD 17)
find_package(helix CONFIG REQUIRED)
add_executable(panda_fk main.cpp)
# Five of the exported libraries, so that each one's exported interface is exercised (the model
# loader is helix::model's).
target_link_libraries(panda_fk PRIVATE helix::kinematics helix::planners helix::model helix::calibration
  helix::runtime)
target_compile_definitions(panda_fk PRIVATE PANDA_MODEL="${HELIX_DATA_DIR}/config/panda.yaml")
