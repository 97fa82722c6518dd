# DDS Security: the keystore (`helix security`, checked with the openssl command line) and
# helixd with its clients under DDS Security, as processes on the loopback.
find_package(tinyxml2 REQUIRED)
helix_add_test(security_keystore_test SOURCES test_keystore.cpp LIBS helix::security tinyxml2::tinyxml2)
add_dependencies(security_keystore_test helix)
if(TARGET helixctl)
  # helixd and helixctl run as processes from HELIX_BIN_DIR; the packet capture needs root.
  helix_add_test(security_daemon_test SOURCES test_secure_daemon.cpp LIBS helix::dds helix::security)
  add_dependencies(security_daemon_test helixd helixctl)
endif()
