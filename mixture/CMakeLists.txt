# mixture/ — the base every other module stands on:
#   cermet_io:      scene parameters, errors and exit codes, checked input and output files (text
#                   and the one HDF5 layer), staged outputs, progress, summaries, and the raster
#                   canvas (text, legends, scale bar, PNG) every picture is drawn on;
#   cermet_mixture: material records, mixing laws, transition profiles, pair strength, the J2
#                   return map, the phase map with its HDF5/PNG/image I/O, and the interface-
#                   gradient operator both solvers and their comparison use.
add_library(cermet_io
  src/io/build_info.cpp
  src/io/errors.cpp
  src/io/input_file.cpp
  src/io/output_file.cpp
  src/io/hdf5_file.cpp
  src/io/canvas.cpp
  src/io/install_paths.cpp
  src/io/parameters.cpp
  src/io/progress.cpp
  src/io/staged_output.cpp
  src/io/summary.cpp)
target_include_directories(cermet_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cermet_io PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE cermet::hdf5 PNG::PNG cermet_warnings)
set_target_properties(cermet_io PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME io)

# Provenance (build_info.cpp): the commit is read at every build (cermet_git_commit.h changes only
# when the commit or the tree's clean state does); the library versions, the compiler and the
# installed layout are facts of this configuration (cermet_build_config.h). Only build_info.cpp
# and install_paths.cpp include them, so a new commit recompiles one file.
set(_cermet_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(cermet_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${_cermet_generated}/cermet_git_commit.h -P ${PROJECT_SOURCE_DIR}/cmake/CermetGitCommit.cmake
  BYPRODUCTS ${_cermet_generated}/cermet_git_commit.h
  COMMENT "cermet: git commit of the source tree")
add_dependencies(cermet_io cermet_git_commit)
target_include_directories(cermet_io PRIVATE $<BUILD_INTERFACE:${_cermet_generated}>)
set(CERMET_DEAL_II_VERSION "not built (CERMET_BUILD_FE=OFF)")
if(CERMET_BUILD_FE)
  set(CERMET_DEAL_II_VERSION ${DEAL_II_PACKAGE_VERSION})
endif()
set(CERMET_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
# Installed programs find their data and scripts relative to themselves (install_paths.hpp); a
# build tree's programs fall back to the source tree.
file(RELATIVE_PATH CERMET_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/cermet)
configure_file(${PROJECT_SOURCE_DIR}/cmake/cermet_build_config.h.in
               ${_cermet_generated}/cermet_build_config.h @ONLY)

add_library(cermet_mixture
  src/mixture/material.cpp
  src/mixture/material_law.cpp
  src/mixture/mixing.cpp
  src/mixture/pair_strength.cpp
  src/mixture/transition_profile.cpp
  src/mixture/j2_return.cpp
  src/mixture/phase_map.cpp
  src/mixture/area_fractions.cpp
  src/mixture/phase_map_hdf5.cpp
  src/mixture/phase_map_png.cpp
  src/mixture/phase_map_image.cpp
  src/mixture/nearest_particle.cpp
  src/mixture/interface_gradient.cpp
  src/scene/specimen.cpp
  src/scene/interface_metric.cpp)
target_include_directories(cermet_mixture PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cermet_mixture PUBLIC cermet_io PRIVATE cermet::hdf5 PNG::PNG cermet_warnings)
set_target_properties(cermet_mixture PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME mixture)
