ptv_add_test(test_dem_unit SOURCES test_collision.cpp test_contact_search.cpp
             LIBS ptv::dem LABELS unit)
