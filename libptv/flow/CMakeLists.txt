# ptv_flow: load-cell flow-rate fitting, clog detection, Beverloo fit, clogging diagram.
# Depends on core, plot and Eigen only (no OpenCV, no HDF5).
add_library(ptv_flow
  src/series.cpp
  src/robust_fit.cpp
  src/flowrate.cpp
  src/synthetic.cpp
  src/beverloo.cpp
  src/runs.cpp
  src/figures.cpp
)
add_library(ptv::flow ALIAS ptv_flow)
target_include_directories(ptv_flow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_flow PUBLIC ptv::core ptv::plot Eigen3::Eigen PRIVATE ptv_warnings)
