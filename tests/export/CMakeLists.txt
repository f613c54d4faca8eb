# ptv::io::export_trajectories: every format parsed back (the LAMMPS dump by libptv/lammps).
ptv_add_test(test_export SOURCES test_export.cpp LIBS ptv::io ptv::lammps LABELS unit TIMEOUT 60)
# `ptv export` as a user runs it: a DEM-like file from `ptv track`, each format,
# and bad input refused with exit status 1 and a message naming it.
if(TARGET ptv)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/tmp/cli)
  add_test(NAME export_cli
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/export_cli.sh $<TARGET_FILE:ptv> ${PROJECT_SOURCE_DIR}/sample_data/clip ${_out})
  set_tests_properties(export_cli PROPERTIES LABELS unit TIMEOUT 300)
endif()
