# ptv::analysis — velocities, region A statistics (PDFs, Tgx, phi), velocity
# fields and series over runs. Consumes only ptv::Trajectories; core + Eigen,
# no OpenCV, no HDF5. Its figures are the second target below (+ plot).
add_library(ptv_analysis
  src/accumulate.cpp
  src/velocity.cpp
  src/region_stats.cpp
  src/params.cpp
  src/time_window.cpp
  src/field.cpp
  src/named_arrays.cpp
  src/run_series.cpp
  src/observables.cpp
  src/order.cpp
  src/alternation.cpp
  src/msd.cpp
)
add_library(ptv::analysis ALIAS ptv_analysis)
target_include_directories(ptv_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_analysis PUBLIC ptv::core Eigen3::Eigen PRIVATE ptv_warnings)

# The figures of the statistics, fields and series (figures.hpp).
add_library(ptv_analysis_figures src/figures.cpp src/run_series_figures.cpp)
add_library(ptv::analysis_figures ALIAS ptv_analysis_figures)
target_include_directories(ptv_analysis_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)  # (the same headers; for the install rules)
target_link_libraries(ptv_analysis_figures PUBLIC ptv::analysis ptv::plot PRIVATE ptv_warnings)
