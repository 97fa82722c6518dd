# DDS Security set-up (OpenSSL): keys, the two CAs, certificates, signed governance and
# permissions documents, secure participant profiles, and the checks helixd and its clients
# run on those files before Fast DDS does. Set-up code only; nothing here is on the loop.
find_package(OpenSSL 3 REQUIRED)
find_package(tinyxml2 REQUIRED)
add_library(helix_security STATIC
  src/pki.cpp
  src/documents.cpp
  src/secure_profile.cpp
  src/profile_check.cpp
  src/keystore.cpp)
add_library(helix::security ALIAS helix_security)
target_include_directories(helix_security PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# io for its atomic file writer (atomic_file.hpp) and the YAML reader (yaml_reader.hpp).
target_link_libraries(helix_security
  PUBLIC helix::kinematics
  PRIVATE helix::io OpenSSL::Crypto tinyxml2::tinyxml2)
