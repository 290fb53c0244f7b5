# cmake --install: the programs, the libraries with their headers and CMake package, the data the
# programs read and the report scripts they run. Everything the programs look up is found relative
# to bin/ (mixture/include/cermet/io/install_paths.hpp), so an installed tree can be moved.
include(CMakePackageConfigHelpers)

set(_cermet_programs)
foreach(program cermet-structure cermet-mca cermet-fe cermet-pipeline cermet-study)
  if(TARGET ${program})
    list(APPEND _cermet_programs ${program})
  endif()
endforeach()
install(TARGETS ${_cermet_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Libraries for other codes: find_package(cermet) gives cermet::io, cermet::mixture,
# cermet::structure, cermet::mca, cermet::fe_light (and cermet::fe with the FE module).
# cermet::warnings and cermet::kernel_flags are in the set only because the static libraries
# name them as link-only dependencies; they add nothing to a consumer's compile.
# A new library that one of these links (even PRIVATE: static libraries pass it on as link-only)
# must join this list, with an EXPORT_NAME and its include folders as $<BUILD_INTERFACE:...> /
# $<INSTALL_INTERFACE:include>; otherwise CMake stops at generate time ("requires target ... that
# is not in any export set").
set(_cermet_libraries cermet_io cermet_mixture cermet_structure cermet_mca cermet_hdf5
                      cermet_warnings cermet_kernel_flags)
if(TARGET cermet_fe_light)
  list(APPEND _cermet_libraries cermet_fe_light)
endif()
set(CERMET_PACKAGE_HAS_FE OFF)
if(TARGET cermet_fe)
  list(APPEND _cermet_libraries cermet_fe)
  set(CERMET_PACKAGE_HAS_FE ON)
endif()
install(TARGETS ${_cermet_libraries} EXPORT cermetTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir mixture/include mca/structure/include mca/solver/include fe_verify/include)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()

set(CERMET_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cermet)
install(EXPORT cermetTargets NAMESPACE cermet:: DESTINATION ${CERMET_PACKAGE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cermetConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cermetConfig.cmake
                              INSTALL_DESTINATION ${CERMET_PACKAGE_DIR}
                              PATH_VARS CERMET_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cermetConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cermetConfig.cmake ${CMAKE_BINARY_DIR}/cermetConfigVersion.cmake
        DESTINATION ${CERMET_PACKAGE_DIR})

# Data: materials and ready scenes keep their layout (scenes name materials as @data/materials/...).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/materials ${PROJECT_SOURCE_DIR}/data/scenes
        DESTINATION ${CERMET_INSTALL_DATADIR})
# The report and plot scripts cermet-pipeline and cermet-study run (/usr/bin/python3).
file(GLOB _cermet_report_scripts ${PROJECT_SOURCE_DIR}/pipelines/report/*.py)
install(FILES ${_cermet_report_scripts} DESTINATION ${CERMET_INSTALL_DATADIR}/report)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
              ${PROJECT_SOURCE_DIR}/CITATION.cff ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
