# LAMMPS text dumps -> physical trajectories (core only). Validation and
# benchmarks against LAMMPS; LAMMPS itself is never needed to build or test.
add_library(ptv_lammps
  src/dump.cpp
)
add_library(ptv::lammps ALIAS ptv_lammps)
target_include_directories(ptv_lammps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_lammps PUBLIC ptv::core PRIVATE ptv_warnings)
