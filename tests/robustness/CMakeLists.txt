# Issue 14 (hostile input): one test per defect, library level and end to end.
ptv_add_test(test_robustness_limits SOURCES test_limits.cpp
             LIBS ptv::lammps ptv::imaging ptv::synth ptv::calib ptv::io ptv::flow ptv::pipeline LABELS unit TIMEOUT 120)
if(TARGET ptv)
  ptv_add_test(test_robustness_cli SOURCES test_cli.cpp LIBS ptv::io ptv::core opencv_imgcodecs LABELS unit TIMEOUT 600)
  add_dependencies(test_robustness_cli ptv)
  target_compile_definitions(test_robustness_cli PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
  # Issue 23 (hostile input, round two): the same, end to end.
  ptv_add_test(test_robustness_round2 SOURCES test_round_two.cpp LIBS ptv::core opencv_core opencv_imgcodecs LABELS unit TIMEOUT 600)
  add_dependencies(test_robustness_round2 ptv)
  target_compile_definitions(test_robustness_round2 PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
endif()
