ptv_add_test(test_lammps_dump SOURCES test_dump.cpp LIBS ptv::lammps LABELS unit TIMEOUT 60)
# ptv import-lammps run as a user would, then read back through io.
if(TARGET ptv AND TARGET ptv_io)
  ptv_add_test(test_lammps_cli SOURCES test_cli.cpp LIBS ptv::lammps ptv::io LABELS unit TIMEOUT 120)
  add_dependencies(test_lammps_cli ptv)
  target_compile_definitions(test_lammps_cli PRIVATE PTV_BIN="$<TARGET_FILE:ptv>")
endif()
# Our DEM vs LAMMPS on a six-grain scene (skips without `lmp`).
if(TARGET ptv_dem)
  ptv_add_test(test_lammps_vs_dem SOURCES test_vs_lammps.cpp LIBS ptv::dem LABELS validation TIMEOUT 120)
endif()
