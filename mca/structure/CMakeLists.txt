# mca/structure/ — the composite structure generator: TiC mesoparticle packing, the modified surface
# layer (dissolution and precipitation), narrow or wide (graded) interfaces and the nano field.
add_library(cermet_structure
  src/structure_parameters.cpp
  src/particle.cpp
  src/packing.cpp
  src/rasterize.cpp
  src/modified_layer.cpp
  src/interface_zone.cpp
  src/nano_field.cpp
  src/generator.cpp
  src/scene_structure.cpp)
target_include_directories(cermet_structure PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cermet_structure PUBLIC cermet_mixture PRIVATE cermet_warnings cermet_kernel_flags)
set_target_properties(cermet_structure PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME structure)
