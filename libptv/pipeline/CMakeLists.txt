# ptv_pipeline: the multi-step jobs that several front ends share (the ptv
# command, the Python module): footage -> detections -> tracks -> trajectories,
# tracks -> statistics, fields and figures.
add_library(ptv_pipeline
  src/track.cpp
  src/track_tally.cpp
  src/tune.cpp
  src/overlay.cpp
  src/report.cpp
  src/report_html.cpp
  src/stats.cpp
)
add_library(ptv::pipeline ALIAS ptv_pipeline)
target_include_directories(ptv_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_pipeline PUBLIC ptv::core ptv::calib ptv::io ptv::imaging ptv::tracking ptv::analysis ptv::analysis_figures ptv::plot
                                   PRIVATE opencv_imgproc opencv_imgcodecs ptv_warnings)
