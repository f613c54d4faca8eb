# The Python package `ptv`: a pybind11 extension (ptv._ptv) over the library
# and a pure-Python layer (ptv/__init__.py: DataFrames, dicts, docstrings).
# Built for PTV_PYTHON_EXECUTABLE (default Debian's /usr/bin/python3, which has
# numpy and pandas). In the build tree the package is build/python/ptv, so
#   PYTHONPATH=build/python /usr/bin/python3 -c "import ptv"
# works without installing; `cmake --install` puts it in PTV_PYTHON_INSTALL_DIR.
set(Python_EXECUTABLE ${PTV_PYTHON_EXECUTABLE})
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "The Python module needs pybind11 (Debian: pybind11-dev, see scripts/install-deps.sh); "
                      "configure with -DPTV_BUILD_PYTHON=OFF to build without it")
endif()
message(STATUS "Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")

if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_ptv_py_dir lib/python3/dist-packages)  # Debian's own layout
else()
  set(_ptv_py_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)  # e.g. /usr/local
endif()
set(PTV_PYTHON_INSTALL_DIR ${_ptv_py_dir} CACHE STRING "Where `cmake --install` puts the package ptv (relative to the prefix)")

set(PTV_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "PYTHONPATH of the build tree's package")
pybind11_add_module(ptv_python MODULE NO_EXTRAS src/module.cpp src/convert.cpp src/interop.cpp src/motion.cpp)
set_target_properties(ptv_python PROPERTIES OUTPUT_NAME _ptv LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ptv)
target_link_libraries(ptv_python PRIVATE ptv::pipeline ptv::flow ptv::synth ptv::dem ptv::dem_summary ptv_warnings)
target_compile_definitions(ptv_python PRIVATE PTV_VERSION="${PROJECT_VERSION}")

# The pure-Python files, copied beside the extension.
file(GLOB _ptv_py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ptv/*.py)
set(_ptv_py_copies "")
foreach(file IN LISTS _ptv_py_files)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ptv/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${CMAKE_CURRENT_BINARY_DIR}/ptv/${name}
                     DEPENDS ${file})
  list(APPEND _ptv_py_copies ${CMAKE_CURRENT_BINARY_DIR}/ptv/${name})
endforeach()
add_custom_target(ptv_python_files ALL DEPENDS ${_ptv_py_copies})
add_dependencies(ptv_python ptv_python_files)

install(TARGETS ptv_python LIBRARY DESTINATION ${PTV_PYTHON_INSTALL_DIR}/ptv)
install(FILES ${_ptv_py_files} DESTINATION ${PTV_PYTHON_INSTALL_DIR}/ptv)
