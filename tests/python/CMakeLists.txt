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
ptv_add_pytest(test_trackpy_shapes.py accuracy)
ptv_add_pytest(test_python_manners.py unit)
ptv_add_pytest(test_report.py unit)
ptv_add_pytest(test_export_readers.py unit)
ptv_add_pytest(test_motion.py unit)

# `pip install --no-build-isolation .` from a copy of the working tree into a
# fresh venv (docs/python.md). The default test lets setup.py build ptv_python
# in this build folder (seconds); the validation one builds the clone afresh.
foreach(variant IN ITEMS reuse fresh)
  set(_env "PYTHONDONTWRITEBYTECODE=1;PTV_PYTHON=${PTV_PYTHON_EXECUTABLE};PTV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  set(_label python)
  if(variant STREQUAL reuse)
    list(APPEND _env "PTV_PIP_REUSE_BUILD=${CMAKE_BINARY_DIR}")
  else()
    set(_label "python;validation")
  endif()
  add_test(NAME python_pip_install_${variant}
           COMMAND ${PTV_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp/pip_install_${variant}
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_pip_install.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_pip_install_${variant} PROPERTIES LABELS "${_label}" TIMEOUT 3600 ENVIRONMENT "${_env}")
endforeach()
