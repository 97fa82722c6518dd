# Whole-file writes (io/): permissions, symbolic links, failures leaving nothing behind.
helix_add_test(io_test SOURCES test_atomic_file.cpp LIBS helix::io)
