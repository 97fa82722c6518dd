helix_add_test(calibration_registration_test SOURCES test_registration.cpp LIBS helix::calibration)
helix_add_test(calibration_pa1_test SOURCES test_pa1.cpp LIBS helix::calibration)
helix_add_test(calibration_hand_eye_test SOURCES test_hand_eye.cpp LIBS helix::calibration)
helix_add_test(calibration_pa1_files_test SOURCES test_pa1_files.cpp LIBS helix::calibration)
helix_add_test(calibration_pivot_test SOURCES test_pivot.cpp LIBS helix::calibration)
# Runs the built `helix` binary (HELIX_BIN_DIR).
helix_add_test(calibration_cli_test SOURCES test_calib_cli.cpp)
add_dependencies(calibration_cli_test helix)
