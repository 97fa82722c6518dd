helix_add_test(calibration_registration_test SOURCES registration_test.cpp LIBS helix::calibration)
helix_add_test(calibration_pa1_test SOURCES pa1_test.cpp LIBS helix::calibration)
helix_add_test(calibration_hand_eye_test SOURCES hand_eye_test.cpp LIBS helix::calibration)
helix_add_test(calibration_pa1_files_test SOURCES pa1_files_test.cpp LIBS helix::calibration)
helix_add_test(calibration_pivot_test SOURCES pivot_test.cpp LIBS helix::calibration)
# Runs the built `helix` binary (HELIX_BIN_DIR).
helix_add_test(calibration_cli_test SOURCES calib_cli_test.cpp)
add_dependencies(calibration_cli_test helix)
