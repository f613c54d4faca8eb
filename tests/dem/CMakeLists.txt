ptv_add_test(test_dem_unit SOURCES test_collision.cpp test_contact_search.cpp test_threads.cpp
             LIBS ptv::dem LABELS unit)
ptv_add_test(test_dem_silo SOURCES test_silo.cpp LIBS ptv::dem LABELS accuracy TIMEOUT 300)
if(TARGET ptv_analysis)
  ptv_add_test(test_dem_validation SOURCES test_validation.cpp LIBS ptv::dem ptv::analysis
               LABELS validation TIMEOUT 3600)
endif()
