ptv_add_test(test_analysis_geometry SOURCES test_geometry.cpp LIBS ptv::core LABELS unit TIMEOUT 60)
ptv_add_test(test_analysis_unit
  SOURCES test_accumulate.cpp test_velocity.cpp test_region_stats.cpp test_field.cpp test_series.cpp
  test_time_window.cpp test_figures.cpp test_order.cpp test_alternation.cpp test_msd.cpp
  LIBS ptv::analysis ptv::analysis_figures LABELS unit TIMEOUT 120)
ptv_add_test(test_analysis_accuracy SOURCES test_noise_bias.cpp LIBS ptv::analysis LABELS accuracy TIMEOUT 120)
# The ptv stats / ptv series commands, run as a user would.
if(TARGET ptv)
  ptv_add_test(test_analysis_cli SOURCES test_cli.cpp test_stats_input.cpp LIBS ptv::analysis ptv::io ptv::calib
               LABELS unit TIMEOUT 180)
  add_dependencies(test_analysis_cli ptv)
  target_compile_definitions(test_analysis_cli PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
endif()
