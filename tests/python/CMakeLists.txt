# pytest suites of the Python package (Debian's python3-pytest), run by ctest
# with the build tree's package on PYTHONPATH and the `ptv` command beside it
# (several tests compare the package with what the command writes).
if(NOT TARGET ptv_python OR NOT TARGET ptv)
  return()
endif()
execute_process(COMMAND ${PTV_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(WARNING "pytest is not installed for ${PTV_PYTHON_EXECUTABLE} (Debian: python3-pytest): "
                  "the Python tests are not registered")
  return()
endif()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)  # pytest makes --basetemp, not its parent
# ptv_add_pytest(FILE LABEL): one ctest test per pytest file.
function(ptv_add_pytest file label)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${PTV_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp/${name} ${CMAKE_CURRENT_SOURCE_DIR}/${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${name} PROPERTIES LABELS ${label} TIMEOUT 900
                       ENVIRONMENT "PYTHONPATH=${PTV_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;PTV_EXE=$<TARGET_FILE:ptv>;PTV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

ptv_add_pytest(test_basics.py unit)
ptv_add_pytest(test_h5md_files.py unit)
ptv_add_pytest(test_flowrate_render.py unit)
ptv_add_pytest(test_track_stats.py accuracy)
ptv_add_pytest(test_docs_example.py accuracy)
ptv_add_pytest(test_simulate.py accuracy)
