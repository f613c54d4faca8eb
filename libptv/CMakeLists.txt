# One target per module; a module depends only on modules before it in this list
# (see ARCHITECTURE.md). A module is added only if its folder exists, so the
# tree builds while modules are still being written. Each module is installed
# and exported as ptv::<module> (cmake/PtvInstall.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/PtvInstall.cmake)
set(PTV_MODULES core plot calib io imaging tracking analysis flow dem dem_summary synth compare lammps pipeline tradeoff)
foreach(module IN LISTS PTV_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
    ptv_install_module(${module})
  endif()
endforeach()
ptv_install_package()
