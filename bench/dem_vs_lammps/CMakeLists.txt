# DEM vs LAMMPS on the same settled packing (run.sh drives it; LAMMPS optional).
add_executable(dem_vs_lammps dem_vs_lammps.cpp)
target_link_libraries(dem_vs_lammps PRIVATE ptv::dem ptv_warnings)
