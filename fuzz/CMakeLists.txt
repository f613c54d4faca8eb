# Fuzz targets of every reader (docs/robustness.md). Each target in targets/
# defines LLVMFuzzerTestOneInput and is built two ways:
#
#  - always (with the tests): linked to replay_main.cpp and run once over its
#    seed corpus (corpus/NAME/) and, one test per file, over the inputs that
#    once crashed it (regressions/NAME/FILE): tests fuzz_replay.NAME and
#    fuzz_regression.NAME.FILE, label unit (the default suite, any compiler).
#  - with -DPTV_FUZZ=ON (clang with libFuzzer, AddressSanitizer and UBSan, in a
#    build folder of its own: scripts/fuzz.sh): fuzz_NAME, run by the tests
#    fuzz.NAME (label fuzz) for PTV_FUZZ_SECONDS on a copy of the corpus.
#
# h5md calls the HDF5 readers in-process, where crashes inside libhdf5 are
# findings; h5md_isolated calls the public readers (libhdf5 in a child
# process) and is replay-only: it replays the h5md corpus and h5md's crashes,
# each of which must end in a clean InputError.
#
# campaign (targets/campaign.py) reads campaign files with the workflow's Python
# reader; libFuzzer does not reach Python, so the script is its own small
# coverage-guided fuzzer, run and replayed the same two ways.
set(PTV_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")

set(_fuzzed cih cihx mraw tracks_csv loadcell_csv runs_csv config scene h5md lammps_dump image run_json)
set(_libs_cih ptv::io)
set(_libs_cihx ptv::io)
set(_libs_mraw ptv::io)
set(_libs_image ptv::io)
set(_libs_h5md ptv::io ptv::calib)
set(_libs_h5md_isolated ptv::io ptv::calib)
set(_libs_tracks_csv ptv::io ptv::calib)
set(_libs_loadcell_csv ptv::flow)
set(_libs_runs_csv ptv::flow)
set(_libs_config ptv::pipeline ptv::flow)
set(_libs_scene ptv::dem)
set(_libs_lammps_dump ptv::lammps)
set(_libs_run_json ptv::calib)
# Which replay driver runs a target's corpus and its regression inputs.
foreach(name IN LISTS _fuzzed)
  set(_corpus_of_${name} ${name})
  set(_regressions_by_${name} ${name})
endforeach()
set(_corpus_of_h5md_isolated h5md)
set(_regressions_by_h5md h5md_isolated)

function(_ptv_fuzz_executable exe name)
  target_link_libraries(${exe} PRIVATE ${_libs_${name}} ptv_warnings)
  # Some targets call readers internal to ptv_io (Photron header, HDF5 in-process).
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/libptv/io/src)
endfunction()

if(PTV_FUZZ)
  foreach(name IN LISTS _fuzzed)
    add_executable(fuzz_${name} targets/${name}.cpp)
    _ptv_fuzz_executable(fuzz_${name} ${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                     $<TARGET_FILE:fuzz_${name}> -max_total_time=${PTV_FUZZ_SECONDS} -timeout=10
                     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-
                     ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 0)
  endforeach()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/campaign)
  add_test(NAME fuzz.campaign
           COMMAND ${PTV_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/targets/campaign.py --seconds ${PTV_FUZZ_SECONDS}
                   --artifact-prefix ${CMAKE_CURRENT_BINARY_DIR}/crash-campaign-
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus/campaign ${CMAKE_CURRENT_SOURCE_DIR}/corpus/campaign)
  set_tests_properties(fuzz.campaign PROPERTIES LABELS fuzz TIMEOUT 0 SKIP_RETURN_CODE 77)
else()
  foreach(name IN LISTS _fuzzed ITEMS h5md_isolated)
    add_executable(fuzz_replay_${name} targets/${name}.cpp replay_main.cpp)
    _ptv_fuzz_executable(fuzz_replay_${name} ${name})
    add_test(NAME fuzz_replay.${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_corpus_of_${name}})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit TIMEOUT 120)
  endforeach()
  foreach(name IN LISTS _fuzzed)
    file(GLOB crashes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
    foreach(crash IN LISTS crashes)
      get_filename_component(crash_name ${crash} NAME)
      add_test(NAME fuzz_regression.${name}.${crash_name} COMMAND fuzz_replay_${_regressions_by_${name}} ${crash})
      set_tests_properties(fuzz_regression.${name}.${crash_name} PROPERTIES LABELS unit TIMEOUT 60)
    endforeach()
  endforeach()
  set(_campaign ${PTV_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/targets/campaign.py --replay)
  add_test(NAME fuzz_replay.campaign COMMAND ${_campaign} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/campaign)
  set_tests_properties(fuzz_replay.campaign PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
  file(GLOB crashes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/campaign/*)
  foreach(crash IN LISTS crashes)
    get_filename_component(crash_name ${crash} NAME)
    add_test(NAME fuzz_regression.campaign.${crash_name} COMMAND ${_campaign} ${crash})
    set_tests_properties(fuzz_regression.campaign.${crash_name} PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
  endforeach()
endif()
