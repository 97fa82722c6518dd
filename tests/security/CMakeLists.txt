# DDS Security: the keystore (`helix security`, checked with the openssl command line) and
# helixd with its clients under DDS Security, as processes on the loopback.
find_package(tinyxml2 REQUIRED)
helix_add_test(security_keystore_test SOURCES test_keystore.cpp LIBS helix::security tinyxml2::tinyxml2)
add_dependencies(security_keystore_test helix)
if(TARGET helixctl)
  # helixd and helixctl run as processes from HELIX_BIN_DIR; the packet capture needs root.
  set(security_daemon_properties "")
  if(HELIX_SANITIZE)
    # Fast DDS's DDS Security leaks, suppressed in these tests only (the file says why).
    set(security_daemon_properties PROPERTIES ENVIRONMENT_MODIFICATION
        "LSAN_OPTIONS=set:suppressions=${PROJECT_SOURCE_DIR}/tools/sanitizers/lsan_dds_security.supp")
  endif()
  helix_add_test(security_daemon_test SOURCES test_secure_daemon.cpp LIBS helix::dds helix::security
                 ${security_daemon_properties})
  add_dependencies(security_daemon_test helixd helixctl)
endif()
