ptv_add_test(test_synth_render SOURCES test_coverage.cpp test_render.cpp LIBS ptv::synth LABELS unit accuracy)
ptv_add_test(test_synth_scenes SOURCES test_scenes.cpp LIBS ptv::synth LABELS unit)
ptv_add_test(test_synth_score SOURCES test_score.cpp LIBS ptv::synth LABELS unit)
