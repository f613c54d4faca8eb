ptv_add_test(test_dem_unit SOURCES test_collision.cpp test_contact_search.cpp
             LIBS ptv::dem LABELS unit)
ptv_add_test(test_dem_silo SOURCES test_silo.cpp LIBS ptv::dem LABELS accuracy TIMEOUT 300)
