add_library(ptv_plot src/gnuplot.cpp src/decimate.cpp)
add_library(ptv::plot ALIAS ptv_plot)
target_include_directories(ptv_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_plot PUBLIC ptv::core PRIVATE ptv_warnings)
