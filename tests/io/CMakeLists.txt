# Whole-file writes (io/): permissions, symbolic links, failures leaving nothing behind; input
# files: every problem named, pipes refused.
helix_add_test(io_test SOURCES test_atomic_file.cpp test_input_file.cpp LIBS helix::io)
