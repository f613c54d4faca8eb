add_library(ptv_tracking
  src/link.cpp
  src/final_frames.cpp
  src/link_params.cpp
  src/filter.cpp
  src/candidates.cpp
  src/assign.cpp
)
add_library(ptv::tracking ALIAS ptv_tracking)
target_include_directories(ptv_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_tracking PUBLIC ptv::core ptv::calib PRIVATE ptv_warnings)
