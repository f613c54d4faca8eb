# Imaging: unit (analytic single disks, params), accuracy (synth ground truth),
# regression (a real photo's count, verified by eye).
ptv_add_test(test_imaging_unit SOURCES test_detect_unit.cpp test_params.cpp test_outline_fit.cpp test_suppress.cpp
             LIBS ptv::imaging ptv::synth LABELS unit)
ptv_add_test(test_imaging_accuracy SOURCES test_detect_accuracy.cpp
             LIBS ptv::imaging ptv::synth LABELS accuracy)
ptv_add_test(test_imaging_regression SOURCES test_detect_regression.cpp
             LIBS ptv::imaging opencv_imgcodecs LABELS regression)
ptv_add_test(test_imaging_footage SOURCES test_detect_footage.cpp
             LIBS ptv::imaging ptv::synth LABELS accuracy)
# The same with the known misses asserted as targets (tests/common/tiers.hpp;
# label targets, opt-in through -L validation or -L targets): fails until they are met.
add_test(NAME imaging_footage_targets COMMAND test_imaging_footage)
set_tests_properties(imaging_footage_targets PROPERTIES ENVIRONMENT PTV_ASSERT_TARGETS=1
                     LABELS "validation;targets" TIMEOUT 900)
ptv_add_test(test_imaging_scale SOURCES test_scale.cpp
             LIBS ptv::imaging ptv::synth opencv_imgcodecs LABELS unit)
ptv_add_test(test_imaging_guided SOURCES test_guided.cpp
             LIBS ptv::imaging ptv::synth opencv_imgcodecs LABELS unit)
ptv_add_test(test_imaging_model_band SOURCES test_model_band.cpp
             LIBS ptv::imaging LABELS unit)
