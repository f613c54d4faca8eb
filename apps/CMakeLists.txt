# The `ptv` command: one executable, one file per subcommand (cmd_*.cpp).
# Each file registers itself with ptv::cli::Registrar, so adding a subcommand
# touches no other file. Argument parsing and I/O only: the work is in libptv.
file(GLOB PTV_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ptv/cmd_*.cpp)
add_executable(ptv ptv/main.cpp ptv/cli.cpp ptv/track_flags.cpp ptv/stats_flags.cpp ${PTV_COMMAND_SOURCES})
target_include_directories(ptv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ptv)
# Link every module that exists; the linker drops what a command does not use.
foreach(module IN ITEMS core plot io imaging tracking calib analysis flow dem dem_summary synth compare lammps pipeline)
  if(TARGET ptv_${module})
    target_link_libraries(ptv PRIVATE ptv_${module})
  endif()
endforeach()
target_link_libraries(ptv PRIVATE CLI11::CLI11 ptv_warnings)
install(TARGETS ptv RUNTIME DESTINATION bin)
