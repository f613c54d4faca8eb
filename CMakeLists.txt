cmake_minimum_required(VERSION 3.20)
project(libptv VERSION 0.1.0 DESCRIPTION "Particle tracking velocimetry and DEM for 2D granular silo flows" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(PTV_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PTV_TOP_LEVEL ON)
endif()
option(PTV_BUILD_TESTS "Build the test suite" ${PTV_TOP_LEVEL})
option(PTV_BUILD_BENCH "Build the benchmarks" ${PTV_TOP_LEVEL})
option(PTV_BUILD_APPS "Build the ptv command" ON)
option(PTV_BUILD_PYTHON "Build the Python module ptv (pybind11, numpy; docs/python.md)" ON)
set(PTV_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "Python the module is built and tested for (Debian's, with numpy and pandas)")
if(PTV_BUILD_PYTHON)
  # The static libraries are linked into a shared extension module. GCC then
  # keeps calls between functions of one file interposable unless told not to.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endif()
# libFuzzer targets of the readers, built by clang with ASan and UBSan in a
# build folder of their own (scripts/fuzz.sh, docs/robustness.md).
option(PTV_FUZZ "Build the libFuzzer targets (clang; instruments everything)" OFF)
if(PTV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PTV_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/PtvOpenCV.cmake)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
find_package(JPEG REQUIRED)
find_package(EXPAT REQUIRED)  # .cihx headers (libexpat1-dev)

# Warnings for our own targets only.
add_library(ptv_warnings INTERFACE)
target_compile_options(ptv_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)

add_subdirectory(libptv)
if(PTV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(PTV_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps)
endif()
if(PTV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(PTV_BUILD_TESTS OR PTV_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(PTV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# API reference from the headers' comments: `cmake --build build --target docs`
# (Doxygen, Debian package doxygen; not part of the default build).
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(docs COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/docs/api
                    COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                    COMMENT "API reference -> ${CMAKE_CURRENT_BINARY_DIR}/docs/api/html/index.html" VERBATIM)
  # Installed with the rest once built (`--target docs` first; skipped otherwise).
  include(GNUInstallDirs)
  install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/docs/api/html/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/api OPTIONAL)
endif()
