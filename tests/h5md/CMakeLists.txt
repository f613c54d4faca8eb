# Every HDF5 file libptv writes follows H5MD 1.1. The checker (h5md_check.cpp)
# reads files with the HDF5 C API alone, after the specification's rules.
add_library(ptv_h5md_check STATIC h5md_check.cpp)
target_link_libraries(ptv_h5md_check PUBLIC hdf5::hdf5 PRIVATE ptv_warnings)
ptv_add_test(test_h5md_standard SOURCES test_h5md_standard.cpp LIBS ptv_h5md_check ptv::io hdf5::hdf5 LABELS unit
             TIMEOUT 60)
add_executable(h5md_check h5md_check_main.cpp)
target_link_libraries(h5md_check PRIVATE ptv_h5md_check)

# The files the commands write, checked as they come out of the commands.
if(TARGET ptv)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/tmp/commands)
  set(_clip ${PROJECT_SOURCE_DIR}/sample_data/clip)
  add_test(NAME h5md_ptv_track
           COMMAND sh -c "\"$1\" track \"$3/frames\" --config \"$3/config.toml\" --frames 0:9 -q --overwrite -o \"$4/track\" && \"$2\" \"$4/track/tracks.h5\""
                   sh $<TARGET_FILE:ptv> $<TARGET_FILE:h5md_check> ${_clip} ${_out})
  set_tests_properties(h5md_ptv_track PROPERTIES LABELS unit FIXTURES_SETUP h5md_tracks TIMEOUT 300)
  add_test(NAME h5md_ptv_stats
           COMMAND sh -c "\"$1\" stats \"$3/track/tracks.h5\" -q --overwrite -o \"$3/stats\" && \"$2\" \"$3/stats/stats.h5\""
                   sh $<TARGET_FILE:ptv> $<TARGET_FILE:h5md_check> ${_out})
  set_tests_properties(h5md_ptv_stats PROPERTIES LABELS unit FIXTURES_REQUIRED h5md_tracks TIMEOUT 300)
  add_test(NAME h5md_ptv_simulate
           COMMAND sh -c "\"$1\" simulate \"$3\" --max-time-s 0.3 -q --overwrite -o \"$4/simulate\" >/dev/null && \"$2\" \"$4/simulate/trajectories.h5\""
                   sh $<TARGET_FILE:ptv> $<TARGET_FILE:h5md_check> ${PROJECT_SOURCE_DIR}/sample_data/scenes/demo_small.toml ${_out})
  set_tests_properties(h5md_ptv_simulate PROPERTIES LABELS unit TIMEOUT 300)
endif()
