add_library(ptv_calib src/calibration.cpp)
add_library(ptv::calib ALIAS ptv_calib)
target_include_directories(ptv_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_calib PUBLIC ptv::core PRIVATE ptv_warnings)
