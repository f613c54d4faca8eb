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
set(PTV_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")

set(_fuzz_targets cih cihx mraw tracks_csv loadcell_csv runs_csv config scene h5md lammps_dump image)
set(_fuzz_libs_cih ptv::io)
set(_fuzz_libs_cihx ptv::io)
set(_fuzz_libs_mraw ptv::io)
set(_fuzz_libs_image ptv::io)
set(_fuzz_libs_h5md ptv::io ptv::calib)
set(_fuzz_libs_tracks_csv ptv::io ptv::calib)
set(_fuzz_libs_loadcell_csv ptv::flow)
set(_fuzz_libs_runs_csv ptv::flow)
set(_fuzz_libs_config ptv::pipeline ptv::flow)
set(_fuzz_libs_scene ptv::dem)
set(_fuzz_libs_lammps_dump ptv::lammps)

foreach(name IN LISTS _fuzz_targets)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/targets/${name}.cpp)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  # The Photron targets call the header parser, which is internal to ptv_io.
  set(private_include ${PROJECT_SOURCE_DIR}/libptv/io/src)

  if(PTV_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE ${_fuzz_libs_${name}} ptv_warnings)
    target_include_directories(fuzz_${name} PRIVATE ${private_include})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                     $<TARGET_FILE:fuzz_${name}> -max_total_time=${PTV_FUZZ_SECONDS} -timeout=10
                     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-
                     ${work} ${corpus})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 0)
    file(MAKE_DIRECTORY ${work})
  else()
    add_executable(fuzz_replay_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${_fuzz_libs_${name}} ptv_warnings)
    target_include_directories(fuzz_replay_${name} PRIVATE ${private_include})
    add_test(NAME fuzz_replay.${name} COMMAND fuzz_replay_${name} ${corpus})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit TIMEOUT 120)
    file(GLOB crashes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
    foreach(crash IN LISTS crashes)
      get_filename_component(crash_name ${crash} NAME)
      add_test(NAME fuzz_regression.${name}.${crash_name} COMMAND fuzz_replay_${name} ${crash})
      set_tests_properties(fuzz_regression.${name}.${crash_name} PROPERTIES LABELS unit TIMEOUT 60)
    endforeach()
  endif()
endforeach()
