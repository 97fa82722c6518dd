# DDS bridge and daemon-over-DDS tests (need Fast DDS: HELIX_BUILD_DAEMON).
if(HELIX_BUILD_DAEMON)
  helix_add_test(dds_bridge_test SOURCES dds_bridge_test.cpp LIBS helix::dds)
endif()
