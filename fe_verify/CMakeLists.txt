# fe_verify/ — deal.II verification module: cermet_fe (library) behind cermet-fe.
#
# Few deal.II translation units (each takes 35–60 s and ~2 GB to compile): the elasto-plastic
# core, the RVE, the bending problem and the post-processing. The rest (material point, settings,
# sampling, synthetic maps, dispatch) is plain C++ and compiles in seconds.
add_library(cermet_fe_light STATIC
  src/material_point.cpp
  src/settings.cpp
  src/sampling.cpp
  src/positivity_limiter.cpp
  src/synthetic_maps.cpp)
target_include_directories(cermet_fe_light PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cermet_fe_light PUBLIC cermet_mixture PRIVATE cermet::hdf5 cermet_warnings)
set_target_properties(cermet_fe_light PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME fe_light)

add_library(cermet_fe
  src/elastoplastic.cc
  src/rve.cc
  src/bending.cc
  src/postprocess.cc
  src/run.cpp)
target_include_directories(cermet_fe PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(cermet_fe PROPERTIES EXPORT_NAME fe)
# Plain signature: deal_ii_setup_target uses it too, and CMake forbids mixing the two.
target_link_libraries(cermet_fe cermet_fe_light cermet_mixture)
deal_ii_setup_target(cermet_fe)
