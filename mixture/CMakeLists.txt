# mixture/ — the base every other module stands on:
#   cermet_io:      scene parameters, errors and exit codes, checked input and output files (text
#                   and the one HDF5 layer), staged outputs, progress, summaries, and the raster
#                   canvas (text, legends, scale bar, PNG) every picture is drawn on;
#   cermet_mixture: material records, mixing laws, transition profiles, pair strength, the J2
#                   return map, the phase map with its HDF5/PNG/image I/O, and the interface-
#                   gradient operator both solvers and their comparison use.
add_library(cermet_io
  src/io/errors.cpp
  src/io/input_file.cpp
  src/io/output_file.cpp
  src/io/hdf5_file.cpp
  src/io/canvas.cpp
  src/io/parameters.cpp
  src/io/progress.cpp
  src/io/staged_output.cpp
  src/io/summary.cpp)
target_include_directories(cermet_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cermet_io PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE cermet::hdf5 PNG::PNG cermet_warnings)
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE CERMET_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
target_compile_definitions(cermet_io PRIVATE
  CERMET_VERSION="${PROJECT_VERSION}" CERMET_GIT_COMMIT="${CERMET_GIT_COMMIT}"
  CERMET_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
set_target_properties(cermet_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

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
target_include_directories(cermet_mixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cermet_mixture PUBLIC cermet_io PRIVATE cermet::hdf5 PNG::PNG cermet_warnings)
set_target_properties(cermet_mixture PROPERTIES POSITION_INDEPENDENT_CODE ON)
