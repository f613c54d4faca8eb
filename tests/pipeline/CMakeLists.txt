# End-to-end: rendered footage with ground truth through the whole PTV chain.
ptv_add_test(test_chain SOURCES test_chain.cpp
             LIBS ptv::synth ptv::imaging ptv::tracking ptv::calib ptv::analysis LABELS accuracy TIMEOUT 900)
# Real footage (no ground truth; counts established by eye): discs.mp4 detected and linked.
ptv_add_test(test_discs_footage SOURCES test_discs_footage.cpp
             LIBS ptv::io ptv::imaging ptv::tracking ptv::calib LABELS regression TIMEOUT 120)
