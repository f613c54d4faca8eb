ptv_add_test(test_dem_unit SOURCES test_collision.cpp test_contact_search.cpp test_threads.cpp test_pair_loop.cpp test_scene.cpp test_reference_forces.cpp
             LIBS ptv::dem LABELS unit)
ptv_add_test(test_dem_silo SOURCES test_silo.cpp LIBS ptv::dem LABELS accuracy TIMEOUT 300)
if(TARGET ptv_analysis)
  ptv_add_test(test_dem_validation SOURCES test_validation.cpp LIBS ptv::dem ptv::analysis
               LABELS validation TIMEOUT 3600)
endif()
# ptv simulate run as a user would (--set, bad input, --threads, resume messages).
if(TARGET ptv)
  ptv_add_test(test_dem_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS unit TIMEOUT 120)
  add_dependencies(test_dem_cli ptv)
  target_compile_definitions(test_dem_cli PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
endif()
