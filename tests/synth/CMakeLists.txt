ptv_add_test(test_synth_render SOURCES test_coverage.cpp test_render.cpp LIBS ptv::synth LABELS unit accuracy)
ptv_add_test(test_synth_scenes SOURCES test_scenes.cpp LIBS ptv::synth LABELS unit)
ptv_add_test(test_synth_score SOURCES test_score.cpp LIBS ptv::synth LABELS unit)
if(TARGET ptv)
  add_test(NAME synth_cli_render
           COMMAND ${CMAKE_COMMAND} -DPTV=$<TARGET_FILE:ptv> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tmp/cli_render
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_check.cmake)
  set_tests_properties(synth_cli_render PROPERTIES LABELS unit TIMEOUT 120)
endif()
