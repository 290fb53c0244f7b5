# Structure generator tests: packing, modified layer, interfaces, image I/O (unit), and
# cermet-structure end to end (exit codes, outputs) plus the shipped scenes.
cermet_add_gtest(test_structure
  SOURCES test_packing.cpp test_modified_layer.cpp test_interface_zone.cpp test_zone_placement.cpp
          test_nearest_particle.cpp
          test_image_io.cpp
  LIBS cermet_structure
  LABELS unit structure)

cermet_add_gtest(test_structure_cli
  SOURCES test_structure_cli.cpp
  LIBS cermet_structure
  LABELS cli structure)
add_dependencies(test_structure_cli cermet-structure)

foreach(scene narrow wide modified)
  cermet_add_cli_test(structure_scene_${scene}
    COMMAND $<TARGET_FILE:cermet-structure> --quiet
            --scene ${PROJECT_SOURCE_DIR}/data/scenes/structure_${scene}.ini
            --out ${CMAKE_CURRENT_BINARY_DIR}/scene_${scene}
    LABELS structure)
endforeach()
cermet_add_cli_test(structure_help COMMAND $<TARGET_FILE:cermet-structure> --help LABELS structure)
