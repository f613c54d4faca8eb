# End-to-end: rendered footage with ground truth through the whole PTV chain.
ptv_add_test(test_chain SOURCES test_chain.cpp
             LIBS ptv::synth ptv::imaging ptv::tracking ptv::calib ptv::analysis LABELS accuracy TIMEOUT 900)
# Real footage (no ground truth; counts established by eye): discs.mp4 detected and linked.
ptv_add_test(test_discs_footage SOURCES test_discs_footage.cpp
             LIBS ptv::io ptv::imaging ptv::tracking ptv::calib opencv_imgcodecs LABELS regression TIMEOUT 120)
# The same clip as a new user runs it: no flags, nothing about the clip given.
ptv_add_test(test_real_no_flags SOURCES test_real_no_flags.cpp
             LIBS ptv::pipeline LABELS regression TIMEOUT 120)
# Footage from an independent renderer (tests/data/independent): targets and
# regression guards always (tests/common/tiers.hpp); the known misses asserted as
# targets in their own entry (label targets, opt-in through -L validation or -L targets).
ptv_add_test(test_independent_footage SOURCES test_independent_footage.cpp
             LIBS ptv::pipeline ptv::synth opencv_imgcodecs opencv_imgproc LABELS accuracy TIMEOUT 900)
add_test(NAME independent_footage_targets COMMAND test_independent_footage)
set_tests_properties(independent_footage_targets PROPERTIES ENVIRONMENT PTV_ASSERT_TARGETS=1
                     LABELS "validation;targets" TIMEOUT 1800)
# ptv tune (issue 10): scores, and the choice on rendered soft-edged footage with truth.
ptv_add_test(test_tune SOURCES test_tune.cpp
             LIBS ptv::pipeline ptv::synth ptv::imaging ptv::tracking ptv::calib ptv::io LABELS accuracy TIMEOUT 300)
# Detection modes (fast|balanced|accurate) and `ptv tradeoff --quick`.
ptv_add_test(test_modes SOURCES test_modes.cpp LIBS ptv::pipeline ptv::tradeoff ptv::synth LABELS accuracy TIMEOUT 300)
if(TARGET ptv)
  # ptv tune end to end: its config.toml through ptv track --config.
  ptv_add_test(test_tune_cli SOURCES test_tune_cli.cpp LIBS ptv::core nlohmann_json::nlohmann_json LABELS unit TIMEOUT 300)
  add_dependencies(test_tune_cli ptv)
  target_compile_definitions(test_tune_cli PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
  add_dependencies(test_modes ptv)
  target_compile_definitions(test_modes PRIVATE PTV_BIN="$<TARGET_FILE:ptv>" PTV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# ptv track's warnings about detections that look little like disks (issue 14).
ptv_add_test(test_track_warnings SOURCES test_track_warnings.cpp
             LIBS ptv::pipeline ptv::synth opencv_imgcodecs LABELS unit TIMEOUT 300)
# ptv track streams its tracks (issue 11): the files equal the in-memory path's; bounded buffers; failed runs leave nothing.
ptv_add_test(test_track_stream SOURCES test_track_stream.cpp
             LIBS ptv::pipeline ptv::synth ptv::io ptv::tracking LABELS unit TIMEOUT 300)
# Golden outputs of the real footage (tests/data/golden, scripts/regenerate-golden.sh)
# and the figures README.md and docs/ quote checked against the stored ones.
ptv_add_test(test_golden_footage SOURCES test_golden_footage.cpp
             LIBS ptv::io ptv::imaging ptv::tracking ptv::calib opencv_imgcodecs LABELS regression TIMEOUT 120)
if(TARGET ptv)
  # DEM -> rendered footage -> PTV (docs/validation.md) through the command: ~5 min, label validation.
  ptv_add_test(test_dem_footage SOURCES test_dem_footage.cpp LIBS ptv::core LABELS validation TIMEOUT 1800)
  add_dependencies(test_dem_footage ptv)
  target_compile_definitions(test_dem_footage PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
endif()
