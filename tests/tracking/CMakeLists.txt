ptv_add_test(test_tracking_unit SOURCES test_link_unit.cpp LIBS ptv::tracking LABELS unit TIMEOUT 60)
ptv_add_test(test_tracking_accuracy SOURCES test_link_accuracy.cpp LIBS ptv::tracking LABELS accuracy TIMEOUT 120)
ptv_add_test(test_tracking_synth SOURCES test_link_synth.cpp LIBS ptv::tracking ptv::synth LABELS accuracy TIMEOUT 120)
ptv_add_test(test_tracking_speed_sweep SOURCES test_link_speed_sweep.cpp LIBS ptv::tracking ptv::synth LABELS validation TIMEOUT 300)
# Streaming: tracking::FinalFrames and Linker(TrackRows::streamed) against the kept linker.
ptv_add_test(test_final_frames SOURCES test_final_frames.cpp LIBS ptv::tracking ptv::synth LABELS unit TIMEOUT 120)
