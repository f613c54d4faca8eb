# Test tiers are ctest labels (see README "Tests"):
#   unit        analytic, fast
#   accuracy    synthetic footage / scenes with known truth
#   regression  stored results that catch unintended change
#   validation  long runs, opt-in: ctest -L validation
#
# ptv_add_test(NAME SOURCES a.cpp b.cpp LIBS ptv::x LABELS unit [TIMEOUT s])
function(ptv_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ptv_warnings)
  target_compile_definitions(${name} PRIVATE PTV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             PTV_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB _ptv_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _ptv_test_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
