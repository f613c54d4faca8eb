# ptv::analysis — velocities, region A statistics (PDFs, Tgx, phi), velocity
# fields and series over runs. Consumes only ptv::Trajectories; core + Eigen
# (+ plot for figures), no OpenCV, no HDF5.
add_library(ptv_analysis
  src/accumulate.cpp
  src/velocity.cpp
  src/region_stats.cpp
  src/params.cpp
  src/time_window.cpp
  src/field.cpp
  src/export.cpp
  src/figures.cpp
  src/series.cpp
  src/observables.cpp
  src/order.cpp
  src/alternation.cpp
  src/msd.cpp
)
add_library(ptv::analysis ALIAS ptv_analysis)
target_include_directories(ptv_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_analysis PUBLIC ptv::core ptv::plot Eigen3::Eigen PRIVATE ptv_warnings)
