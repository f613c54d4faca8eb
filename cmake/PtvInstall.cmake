# Install rules for the libraries, their public headers and the CMake package
# (find_package(libptv CONFIG) -> ptv::core, ptv::io, ..., ptv::pipeline).
# Called once per module from libptv/CMakeLists.txt, so a module's own
# CMakeLists.txt needs no install code.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PTV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/libptv CACHE STRING
    "Where the CMake package files go, relative to the install prefix")

# ptv_install_module(MODULE): every library target the module's folder
# defines (ptv_MODULE, and e.g. ptv_MODULE_extra) is installed and exported
# as ptv::MODULE (ptv::MODULE_extra); MODULE/include/ (the public headers,
# ptv/MODULE/*.hpp) goes to include/. Include directories given as source
# paths are rewritten into build-tree and install-tree forms.
function(ptv_install_module module)
  get_property(targets DIRECTORY ${PROJECT_SOURCE_DIR}/libptv/${module} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(NOT type MATCHES "^(STATIC|SHARED)_LIBRARY$" OR NOT target MATCHES "^ptv_")
      continue()
    endif()
    string(REGEX REPLACE "^ptv_" "" name ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
    get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
    set(rewritten "")
    foreach(dir IN LISTS dirs)
      if(dir MATCHES "^\\$<")
        list(APPEND rewritten "${dir}")
      else()
        list(APPEND rewritten "$<BUILD_INTERFACE:${dir}>")
      endif()
    endforeach()
    list(APPEND rewritten "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${rewritten}")
    install(TARGETS ${target} EXPORT libptvTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/libptv/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# The package files, after every module has called ptv_install_module.
function(ptv_install_package)
  # Static libraries name their private dependencies in the export; the
  # warning flags target is one (it carries compile options only, which a
  # consumer does not inherit through LINK_ONLY).
  set_target_properties(ptv_warnings PROPERTIES EXPORT_NAME warnings)
  install(TARGETS ptv_warnings EXPORT libptvTargets)
  install(EXPORT libptvTargets NAMESPACE ptv:: DESTINATION ${PTV_INSTALL_CMAKEDIR})
  set(PTV_HDF5_LIBRARIES ${HDF5_C_LIBRARIES})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/libptvConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/libptvConfig.cmake
                                INSTALL_DESTINATION ${PTV_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/libptvConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/libptvConfig.cmake ${PROJECT_BINARY_DIR}/libptvConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/PtvOpenCV.cmake
          DESTINATION ${PTV_INSTALL_CMAKEDIR})
endfunction()
