# Whole-file writes (io/): permissions, symbolic links, failures leaving nothing behind.
helix_add_test(io_test SOURCES atomic_file_test.cpp LIBS helix::io)
