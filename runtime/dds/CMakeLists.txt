# DDS: C++ types generated from idl/ by fastddsgen at build time, and the bridge between the
# control loop and Fast DDS (participant from an XML profile, topics under a prefix, lock-free
# queues to a DDS thread). Only helixd, helixctl, the simulated driver and their tests link it.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Boost REQUIRED)  # header-only: boost::lockfree
find_package(Threads REQUIRED)
find_program(HELIX_FASTDDSGEN fastddsgen REQUIRED)

set(helix_idl_types JointState JointCommand ControllerStatus MotionRequest MotionReply TrajectoryRequest)
set(helix_idl_dir ${PROJECT_SOURCE_DIR}/idl)
set(helix_idl_out ${CMAKE_CURRENT_BINARY_DIR}/generated/helix/msg)
set(helix_idl_files "")
set(helix_idl_sources "")
foreach(type ${helix_idl_types})
  list(APPEND helix_idl_files ${helix_idl_dir}/${type}.idl)
  list(APPEND helix_idl_sources
    ${helix_idl_out}/${type}.h ${helix_idl_out}/${type}.cxx
    ${helix_idl_out}/${type}PubSubTypes.h ${helix_idl_out}/${type}PubSubTypes.cxx)
endforeach()

# One fastddsgen run for all files: the JVM start-up dominates its time.
add_custom_command(
  OUTPUT ${helix_idl_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${helix_idl_out}
  COMMAND ${HELIX_FASTDDSGEN} -replace -d ${helix_idl_out} ${helix_idl_files}
  DEPENDS ${helix_idl_files}
  COMMENT "fastddsgen: C++ types from idl/*.idl"
  VERBATIM)

add_library(helix_dds_types STATIC ${helix_idl_sources})
add_library(helix::dds_types ALIAS helix_dds_types)
# Included as <helix/msg/JointState.h>; SYSTEM so generated code is not held to -Werror.
target_include_directories(helix_dds_types SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_include_directories(helix_dds_types PUBLIC $<INSTALL_INTERFACE:include>)
target_include_directories(helix_dds_types PRIVATE ${helix_idl_out})
target_compile_options(helix_dds_types PRIVATE -w)
target_link_libraries(helix_dds_types PUBLIC fastcdr fastrtps)

# ROS 2 message types from idl/ros2/<package>/msg/<Type>.idl, rosidl-style IDL: -typeros2
# names them <package>::msg::dds_::<Type>_ on the wire, as ROS 2's rmw does. fastddsgen writes
# every file (with those it includes) into one folder, but the generated code includes
# "<package>/msg/<Type>.h": the files are moved into that layout afterwards.
set(helix_ros2_types
  builtin_interfaces/msg/Time builtin_interfaces/msg/Duration std_msgs/msg/Header
  sensor_msgs/msg/JointState trajectory_msgs/msg/JointTrajectoryPoint
  trajectory_msgs/msg/JointTrajectory geometry_msgs/msg/Vector3 geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Transform geometry_msgs/msg/Twist trajectory_msgs/msg/MultiDOFJointTrajectoryPoint
  control_msgs/msg/JointTrajectoryControllerState)
set(helix_ros2_idl_dir ${PROJECT_SOURCE_DIR}/idl/ros2)
set(helix_ros2_root ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2)
set(helix_ros2_flat ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2_flat)
set(helix_ros2_idl_files "")
set(helix_ros2_sources "")
set(helix_ros2_moves "")
foreach(type ${helix_ros2_types})
  get_filename_component(name ${type} NAME)
  get_filename_component(folder ${type} DIRECTORY)
  list(APPEND helix_ros2_idl_files ${helix_ros2_idl_dir}/${type}.idl)
  foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
    list(APPEND helix_ros2_sources ${helix_ros2_root}/${type}${suffix})
    list(APPEND helix_ros2_moves
      COMMAND ${CMAKE_COMMAND} -E copy ${helix_ros2_flat}/${name}${suffix} ${helix_ros2_root}/${folder}/)
  endforeach()
endforeach()
set(helix_ros2_folders "")
foreach(type ${helix_ros2_types})
  get_filename_component(folder ${type} DIRECTORY)
  list(APPEND helix_ros2_folders ${helix_ros2_root}/${folder})
endforeach()
list(REMOVE_DUPLICATES helix_ros2_folders)
add_custom_command(
  OUTPUT ${helix_ros2_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${helix_ros2_flat} ${helix_ros2_folders}
  COMMAND ${HELIX_FASTDDSGEN} -typeros2 -replace -I ${helix_ros2_idl_dir} -d ${helix_ros2_flat}
          ${helix_ros2_idl_files}
  ${helix_ros2_moves}
  DEPENDS ${helix_ros2_idl_files}
  COMMENT "fastddsgen -typeros2: C++ types from idl/ros2/"
  VERBATIM)

add_library(helix_ros2_types STATIC ${helix_ros2_sources})
add_library(helix::ros2_types ALIAS helix_ros2_types)
# Included as <sensor_msgs/msg/JointState.h>; SYSTEM so generated code is not held to -Werror.
# Installed under include/helix/ros2, away from a ROS 2 installation's own headers.
target_include_directories(helix_ros2_types SYSTEM PUBLIC $<BUILD_INTERFACE:${helix_ros2_root}>)
target_include_directories(helix_ros2_types PUBLIC $<INSTALL_INTERFACE:include/helix/ros2>)
target_compile_options(helix_ros2_types PRIVATE -w)
target_link_libraries(helix_ros2_types PUBLIC fastcdr fastrtps)

add_library(helix_dds STATIC
  dds_settings.cpp
  pump_thread.cpp
  dds_participant.cpp
  qos.cpp
  conversions.cpp
  daemon_presence.cpp
  ros2_joint_states.cpp
  ros2_joint_trajectory.cpp
  ros2_controller_state.cpp
  dds_controller_io.cpp
  dds_arm_backend.cpp
  dds_client.cpp)
add_library(helix::dds ALIAS helix_dds)
target_include_directories(helix_dds PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime> $<INSTALL_INTERFACE:include/helix/runtime>)
target_link_libraries(helix_dds PUBLIC helix_dds_types helix_ros2_types helix::config helix::security Boost::headers Threads::Threads)
if(HELIX_SANITIZE)
  # Fast DDS's own sized-delete mismatch, turned off in the executables that link it (the file
  # says why).
  target_sources(helix_dds INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fast_dds_asan_options.cpp>)
endif()
target_compile_definitions(helix_dds PUBLIC
  HELIX_DEFAULT_DDS_PROFILE="${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
