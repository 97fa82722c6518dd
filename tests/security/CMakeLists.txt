# DDS Security: the keystore (`helix security`, checked with the openssl command line) and
# helixd with its clients under DDS Security, as processes on the loopback.
find_package(tinyxml2 REQUIRED)
helix_add_test(security_keystore_test SOURCES test_keystore.cpp LIBS helix::security tinyxml2::tinyxml2)
add_dependencies(security_keystore_test helix)
if(TARGET helixctl)
  # helixd and helixctl run as processes from HELIX_BIN_DIR; the packet capture needs root.
  set(security_daemon_properties "")
  if(HELIX_SANITIZE)
    # Fast DDS's leaks on refused handshakes are named in tools/sanitizers/lsan.supp by their Fast
    # DDS frame, which only the full unwinder reaches through OpenSSL (no frame pointers there),
    # as deep as 100 frames. It slows every allocation, so only these tests (and the helixd,
    # helixctl and driver processes they start) run with it.
    set(security_daemon_properties PROPERTIES ENVIRONMENT_MODIFICATION
        "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0:malloc_context_size=100")
  endif()
  helix_add_test(security_daemon_test SOURCES test_secure_daemon.cpp LIBS helix::dds helix::security
                 ${security_daemon_properties})
  add_dependencies(security_daemon_test helixd helixctl)
endif()
