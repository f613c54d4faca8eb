# OpenCV from Debian's component packages (libopencv-core-dev, -imgproc-dev,
# -imgcodecs-dev, -videoio-dev). Those ship headers and libraries but not
# OpenCVConfig.cmake (which comes with the libopencv-dev meta-package and its
# VTK/Qt dependencies), so we locate them ourselves when no config is found and
# expose the same target names OpenCV's config would: opencv_core, ...
# Also used by the installed libptvConfig.cmake (once per project).
if(TARGET opencv_core)
  return()
endif()
find_package(OpenCV QUIET CONFIG COMPONENTS core imgproc imgcodecs videoio)
if(OpenCV_FOUND)
  message(STATUS "OpenCV ${OpenCV_VERSION} (CMake config)")
  return()
endif()
find_path(PTV_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_path(PTV_OPENCV_ARCH_INCLUDE opencv2/cvconfig.h PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}
          PATH_SUFFIXES opencv4)
foreach(component core imgproc imgcodecs videoio)
  find_library(PTV_OPENCV_${component}_LIB opencv_${component} REQUIRED)
  add_library(opencv_${component} SHARED IMPORTED)
  set_target_properties(opencv_${component} PROPERTIES IMPORTED_LOCATION ${PTV_OPENCV_${component}_LIB})
  target_include_directories(opencv_${component} INTERFACE ${PTV_OPENCV_INCLUDE})
  if(PTV_OPENCV_ARCH_INCLUDE)
    target_include_directories(opencv_${component} INTERFACE ${PTV_OPENCV_ARCH_INCLUDE})
  endif()
endforeach()
message(STATUS "OpenCV from component packages: ${PTV_OPENCV_INCLUDE}")
