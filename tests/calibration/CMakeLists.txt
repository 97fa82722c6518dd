helix_add_test(calibration_registration_test SOURCES registration_test.cpp LIBS helix::calibration)
helix_add_test(calibration_pa1_test SOURCES pa1_test.cpp LIBS helix::calibration)
helix_add_test(calibration_hand_eye_test SOURCES hand_eye_test.cpp LIBS helix::calibration)
