# ptv_imaging: particle detection (Hough seed -> sub-pixel refinement), pixels.
add_library(ptv_imaging
  src/detect.cpp
  src/params.cpp
  src/preprocess.cpp
  src/outline.cpp
  src/model.cpp
  src/model_band.cpp
  src/detect_model.cpp
  src/shaded.cpp
  src/detector.cpp
  src/guided.cpp
  src/scale.cpp
)
add_library(ptv::imaging ALIAS ptv_imaging)
target_include_directories(ptv_imaging PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ptv_imaging PUBLIC ptv::core ptv::calib opencv_core opencv_imgproc Eigen3::Eigen
                                  PRIVATE Threads::Threads ptv_warnings)
