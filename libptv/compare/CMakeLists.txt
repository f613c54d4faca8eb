add_library(ptv_compare src/compare.cpp)
add_library(ptv::compare ALIAS ptv_compare)
target_include_directories(ptv_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_compare PUBLIC ptv::core ptv::plot ptv::analysis PRIVATE ptv_warnings)
