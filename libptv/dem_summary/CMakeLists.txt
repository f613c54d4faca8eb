# What a finished DEM run gives its user (summary.json content, RunInfo,
# nominal camera, cell outline, trajectories.h5 parameters): the DEM's results through the analysis
# module's statistics, so it stands above both (ptv::dem stays core-only).
add_library(ptv_dem_summary src/summary.cpp)
add_library(ptv::dem_summary ALIAS ptv_dem_summary)
target_include_directories(ptv_dem_summary PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_dem_summary PUBLIC ptv::dem ptv::analysis PRIVATE ptv::calib ptv_warnings)
