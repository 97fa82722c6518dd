include(GoogleTest)

# Replaces the global allocation functions of the test binaries that link it.
# Also the scratch folders (support/temp_file.hpp) that tests write their files in.
add_library(helix_test_support STATIC support/allocation_counter.cpp support/temp_file.cpp)
target_include_directories(helix_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Real calibration data sets, shipped in tests/fixtures (its README says where they come from).
# Override with -DHELIX_FIXTURES_DIR=... or the environment variable of that name.
if(NOT HELIX_FIXTURES_DIR)
  if(DEFINED ENV{HELIX_FIXTURES_DIR})
    set(HELIX_FIXTURES_DIR "$ENV{HELIX_FIXTURES_DIR}")
  else()
    set(HELIX_FIXTURES_DIR "${PROJECT_SOURCE_DIR}/tests/fixtures")
  endif()
endif()
if(NOT EXISTS "${HELIX_FIXTURES_DIR}/README.md")
  message(WARNING "helix: calibration fixtures not found at ${HELIX_FIXTURES_DIR}: the calibration "
                  "tests will fail. Set HELIX_FIXTURES_DIR to a folder with pa1/ and handeye/.")
endif()

# helix_add_test(NAME SOURCES ... LIBS ... [PROPERTIES KEY VALUE ...]): one GoogleTest binary,
# each of its tests a CTest test (with the given test properties as well).
function(helix_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} helix_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HELIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HELIX_FIXTURES_DIR="${HELIX_FIXTURES_DIR}"
    HELIX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${T_PROPERTIES})
endfunction()

foreach(area kinematics io planners calibration runtime tools security install ros2)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Every #include of the project's own files looks down the layers or sideways, never up
# (tests/layers/check_layers.py has the table of folders and layers).
add_test(NAME include_layers
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
    --repo ${PROJECT_SOURCE_DIR})

# Every command in README.md's sh blocks, run as a user would type it (tests/docs/readme_commands.py),
# helixd on domain 198.
if(HELIX_BUILD_DAEMON)
  add_test(NAME readme_commands
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_commands.py
      --repo ${PROJECT_SOURCE_DIR} --build ${CMAKE_BINARY_DIR} --domain 198)
  set_tests_properties(readme_commands PROPERTIES TIMEOUT 900)
endif()
