# ptv_flow: load-cell flow-rate fitting, clog detection, Beverloo fit, clogging diagram.
# Depends on core and Eigen only (no OpenCV, no HDF5); its figures are the
# second target below (+ plot).
add_library(ptv_flow
  src/mass_series.cpp
  src/robust_fit.cpp
  src/flowrate.cpp
  src/synthetic.cpp
  src/beverloo.cpp
  src/runs.cpp
)
add_library(ptv::flow ALIAS ptv_flow)
target_include_directories(ptv_flow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_flow PUBLIC ptv::core Eigen3::Eigen PRIVATE ptv_warnings)

# The flow module's figures (figures.hpp).
add_library(ptv_flow_figures src/figures.cpp)
add_library(ptv::flow_figures ALIAS ptv_flow_figures)
target_include_directories(ptv_flow_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)  # (the same headers; for the install rules)
target_link_libraries(ptv_flow_figures PUBLIC ptv::flow ptv::plot PRIVATE ptv_warnings)
