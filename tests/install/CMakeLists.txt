# The installed tree: `cmake --install` into a scratch prefix, then a project outside this build
# (consumer/) found through find_package(helix CONFIG), built and run against it.
# install_built builds what the install copies (a no-op after a full build), so the test can
# also run alone: ctest -R install_consumer.
set(helix_install_test_targets helix helixd helix_model helix_calibration helix_config helix_security helix_runtime)
foreach(target helixctl helix-sim-driver helix_dds helix_dds_types)
  if(TARGET ${target})
    list(APPEND helix_install_test_targets ${target})
  endif()
endforeach()
add_test(NAME install_built
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${helix_install_test_targets})
set_tests_properties(install_built PROPERTIES FIXTURES_SETUP helix_install_built TIMEOUT 1800)

add_test(NAME install_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/scratch ${CMAKE_CXX_COMPILER}
          "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install_consumer PROPERTIES FIXTURES_REQUIRED helix_install_built TIMEOUT 300)
