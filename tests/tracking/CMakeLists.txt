ptv_add_test(test_tracking_unit SOURCES test_link_unit.cpp LIBS ptv::tracking LABELS unit TIMEOUT 60)
