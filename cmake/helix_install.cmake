# `cmake --install build --prefix P`, the package config behind find_package(helix CONFIG) and
# the Debian package (`cpack -G DEB` in the build tree). Included from the top CMakeLists.txt
# after every library and tool is defined.
#
# Layout under P:
#   include/helix/...           the libraries' public headers (kinematics, planners, ...)
#   include/helix/runtime/...   runtime/'s headers, included as "types/motion_types.hpp"
#   include/helix/msg/...       the C++ types fastddsgen generates from idl/
#   lib/.../libhelix_*.a        the static libraries
#   lib/.../cmake/helix/        helixConfig.cmake, helixConfigVersion.cmake, helixTargets.cmake
#   bin/                        helix, helixd, helixctl, helix-sim-driver
#   share/helix/config, idl, plot
# bin/ and share/helix are fixed: an installed tool finds its data as ../share/helix beside its
# own bin/ folder (runtime/config/data_files.hpp).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HELIX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/helix)
set(HELIX_INSTALL_DATADIR share/helix)

# Libraries exported as helix::<name>, from the targets helix_<name>. A new library is one more
# name here (its <name>/include folder, if any, is installed with it; runtime/ headers are
# installed as a whole below); a new third-party dependency is one more find_dependency line in
# cmake/helixConfig.cmake.in and one more Debian package in CPACK_DEBIAN_PACKAGE_DEPENDS.
set(helix_exported_libraries kinematics io planners model calibration config security runtime)
if(TARGET helix_dds)
  list(APPEND helix_exported_libraries dds_types ros2_types dds)
endif()

foreach(name IN LISTS helix_exported_libraries)
  set_target_properties(helix_${name} PROPERTIES EXPORT_NAME ${name})
  # Libraries built with a sanitizer call its run-time library: whatever links them, also a
  # project outside this tree, must link it too.
  if(HELIX_SANITIZER_FLAGS)
    target_link_options(helix_${name} INTERFACE ${HELIX_SANITIZER_FLAGS})
  endif()
  install(TARGETS helix_${name} EXPORT helixTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${name}/include)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${name}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()

set(helix_runtime_header_excludes "")
if(NOT TARGET helix_dds)
  set(helix_runtime_header_excludes PATTERN dds EXCLUDE)
endif()
# controller_impl.hpp holds the controller's member definitions: compiled into the library
# for each joint count (controller_N.cpp), never included by a user of it.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helix/runtime
  FILES_MATCHING PATTERN "*.hpp" PATTERN "controller_impl.hpp" EXCLUDE ${helix_runtime_header_excludes})

if(TARGET helix_dds)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/runtime/dds/generated/helix/msg/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helix/msg FILES_MATCHING PATTERN "*.h")
  install(DIRECTORY ${PROJECT_BINARY_DIR}/runtime/dds/generated/ros2/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/helix/ros2 FILES_MATCHING PATTERN "*.h")
  # The build tree's default profile is the source tree's file; a program built against the
  # installed package gets the installed copy instead.
  get_target_property(helix_dds_definitions helix_dds INTERFACE_COMPILE_DEFINITIONS)
  list(FILTER helix_dds_definitions EXCLUDE REGEX "^HELIX_DEFAULT_DDS_PROFILE=")
  list(APPEND helix_dds_definitions
    "$<BUILD_INTERFACE:HELIX_DEFAULT_DDS_PROFILE=\"${PROJECT_SOURCE_DIR}/config/dds/loopback.xml\">"
    "$<INSTALL_INTERFACE:HELIX_DEFAULT_DDS_PROFILE=\"$<INSTALL_PREFIX>/${HELIX_INSTALL_DATADIR}/config/dds/loopback.xml\">")
  set_target_properties(helix_dds PROPERTIES INTERFACE_COMPILE_DEFINITIONS "${helix_dds_definitions}")
endif()

if(HELIX_NATIVE_ARCH)
  # The libraries were compiled with Eigen's alignment held at 16 bytes (top CMakeLists.txt);
  # a consumer compiled for AVX would otherwise lay out the shared Eigen members at 32.
  target_compile_definitions(helix_kinematics INTERFACE $<INSTALL_INTERFACE:EIGEN_MAX_ALIGN_BYTES=16>)
endif()

install(EXPORT helixTargets NAMESPACE helix:: FILE helixTargets.cmake DESTINATION ${HELIX_INSTALL_CMAKEDIR})

set(HELIX_CONFIG_HAVE_DDS OFF)
if(TARGET helix_dds)
  set(HELIX_CONFIG_HAVE_DDS ON)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/helixConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/helixConfig.cmake
  INSTALL_DESTINATION ${HELIX_INSTALL_CMAKEDIR}
  PATH_VARS HELIX_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/helixConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/helixConfig.cmake ${PROJECT_BINARY_DIR}/cmake/helixConfigVersion.cmake
  DESTINATION ${HELIX_INSTALL_CMAKEDIR})

# The tools (not the benchmarks, not the tests).
set(helix_installed_tools helix helixd)
foreach(tool helixctl helix-sim-driver)
  if(TARGET ${tool})
    list(APPEND helix_installed_tools ${tool})
  endif()
endforeach()
install(TARGETS ${helix_installed_tools} RUNTIME DESTINATION bin)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${HELIX_INSTALL_DATADIR}/config)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/ DESTINATION ${HELIX_INSTALL_DATADIR}/idl)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot/helix_plot.py DESTINATION ${HELIX_INSTALL_DATADIR}/plot)

# Debian package: `cpack -G DEB` in the build tree writes helix_<version>_<arch>.deb. The tools
# link the static helix libraries and these shared ones: the packages are dpkg -S of their
# NEEDED entries, the versions dpkg-shlibdeps's on Debian 12.
set(CPACK_PACKAGE_NAME helix)
set(CPACK_PACKAGE_VENDOR "helix")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Real-time-style control runtime for serial robot arms (helixd, helixctl, helix) and its C++ libraries")
set(CPACK_PACKAGE_INSTALL_DIRECTORY helix)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "helix maintainers <helix@localhost>" CACHE STRING "Maintainer field of the .deb")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.35), libgcc-s1 (>= 3.0), libstdc++6 (>= 11), \
libyaml-cpp0.7 (>= 0.7.0), libssl3 (>= 3.0.0), libtinyxml2-9 (>= 8.0.0), \
liburdfdom-model3.0 (>= 3.0.1), libconsole-bridge1.0 (>= 1.0.1)")
if(TARGET helix_dds)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libfastrtps2.9 (>= 2.9.1+ds), libfastcdr1 (>= 1.0.16)")
endif()
# helix plot draws with matplotlib; everything else works without it.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-matplotlib")
# What find_package(helix) needs to build against the installed headers and static libraries.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
  "cmake, libeigen3-dev, libyaml-cpp-dev, libboost-dev, libssl-dev, libtinyxml2-dev, liburdfdom-dev, libfastrtps-dev, libfastcdr-dev")
include(CPack)
