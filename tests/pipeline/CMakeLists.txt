# End-to-end: rendered footage with ground truth through the whole PTV chain.
ptv_add_test(test_chain SOURCES test_chain.cpp
             LIBS ptv::synth ptv::imaging ptv::tracking ptv::calib ptv::analysis LABELS accuracy TIMEOUT 900)
