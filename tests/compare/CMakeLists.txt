ptv_add_test(test_compare SOURCES test_compare.cpp LIBS ptv::compare ptv::compare_figures LABELS unit)
