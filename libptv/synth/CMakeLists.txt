add_library(ptv_synth
  src/coverage.cpp
  src/render.cpp
  src/scenes.cpp
  src/score.cpp
)
add_library(ptv::synth ALIAS ptv_synth)
target_include_directories(ptv_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_synth PUBLIC ptv::core opencv_core opencv_imgproc opencv_imgcodecs
                                PRIVATE ptv_warnings)
