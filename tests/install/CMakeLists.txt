# The installed tree works for code outside this project: `cmake --install`
# into build/tests/install/prefix, then a tiny CMake project (consumer/) finds
# libptv there with find_package(libptv CONFIG), builds against the installed
# headers and libraries and runs; and the installed Python package imports.
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
# A fresh prefix each time: remove, then install (a small script, as add_test
# takes one command).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/install_tree.cmake
     "file(REMOVE_RECURSE \"${_prefix}\")\n"
     "execute_process(COMMAND \"${CMAKE_COMMAND}\" --install \"${PROJECT_BINARY_DIR}\" --prefix \"${_prefix}\" "
     "RESULT_VARIABLE rc OUTPUT_QUIET)\n"
     "if(rc)\n  message(FATAL_ERROR \"cmake --install failed: \${rc}\")\nendif()\n")
add_test(NAME install_tree COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_BINARY_DIR}/install_tree.cmake)
set_tests_properties(install_tree PROPERTIES LABELS unit FIXTURES_SETUP ptv_installed TIMEOUT 300)

set(_launcher "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
# The build's own flags: the installed libraries of an instrumented build
# (scripts/sanitize.sh) link only with the same -fsanitize flags.
set(_flags "")
if(CMAKE_CXX_FLAGS)
  list(APPEND _flags "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}")
endif()
if(CMAKE_EXE_LINKER_FLAGS)
  list(APPEND _flags "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}")
endif()
add_test(NAME install_consumer
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_BUILD_TYPE=Release
                                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${_launcher} ${_flags}
                 --test-command ptv_consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer_tmp)
set_tests_properties(install_consumer PROPERTIES LABELS unit FIXTURES_REQUIRED ptv_installed TIMEOUT 900)

if(TARGET ptv_python)
  add_test(NAME install_python
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${_prefix}/${PTV_PYTHON_INSTALL_DIR} PYTHONDONTWRITEBYTECODE=1
                   ${PTV_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_python.py ${_prefix})
  set_tests_properties(install_python PROPERTIES LABELS unit FIXTURES_REQUIRED ptv_installed TIMEOUT 120)
endif()

if(TARGET ptv_help_pages)
  add_test(NAME install_help_pages COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_help_pages.sh ${_prefix})
  set_tests_properties(install_help_pages PROPERTIES LABELS unit FIXTURES_REQUIRED ptv_installed TIMEOUT 60)
endif()
