ptv_add_test(test_calib SOURCES test_calibration.cpp LIBS ptv::calib LABELS unit)
