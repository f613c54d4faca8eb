# The `ptv` command: one executable, one file per subcommand (cmd_*.cpp).
# Each file registers itself with ptv::cli::Registrar, so adding a subcommand
# touches no other file. Argument parsing and I/O only: the work is in libptv.
file(GLOB PTV_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ptv/cmd_*.cpp)
add_executable(ptv ptv/main.cpp ptv/cli.cpp ptv/track_flags.cpp ptv/stats_flags.cpp ${PTV_COMMAND_SOURCES})
target_include_directories(ptv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ptv)
# Link every module that exists; the linker drops what a command does not use.
foreach(module IN ITEMS core plot io imaging tracking calib analysis analysis_figures flow flow_figures dem dem_summary synth compare compare_figures lammps pipeline tradeoff)
  if(TARGET ptv_${module})
    target_link_libraries(ptv PRIVATE ptv_${module})
  endif()
endforeach()
target_link_libraries(ptv PRIVATE CLI11::CLI11 ptv_warnings)
target_compile_definitions(ptv PRIVATE PTV_VERSION="${PROJECT_VERSION}")
install(TARGETS ptv RUNTIME DESTINATION bin)

# The man page (ptv.1) and the bash completion, generated from the command's
# own --help after each build of it (cmake/PtvHelpPages.cmake).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ptv.1 ${CMAKE_CURRENT_BINARY_DIR}/ptv.bash
                   COMMAND ${CMAKE_COMMAND} -DPTV=$<TARGET_FILE:ptv> -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                           -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/PtvHelpPages.cmake
                   DEPENDS ptv ${PROJECT_SOURCE_DIR}/cmake/PtvHelpPages.cmake
                   COMMENT "ptv.1 and bash completion from ptv --help")
add_custom_target(ptv_help_pages ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/ptv.1 ${CMAKE_CURRENT_BINARY_DIR}/ptv.bash)
include(GNUInstallDirs)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ptv.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ptv.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME ptv)
