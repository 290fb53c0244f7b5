# cermet-pipeline: the stages of docs/theory/file-contract.md §1 on one scene (pipelines/pipeline/), the MCA-FE
# comparison (pipelines/compare/, also used by the cross-validation tests) and the report
# (pipelines/report/make_report.py). It runs cermet-structure, cermet-mca and cermet-fe as child
# processes from its own folder, so it depends on them; it links only their scene declarations.
add_library(cermet_compare STATIC
  ${CMAKE_CURRENT_LIST_DIR}/compare/table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/compare/fields.cpp
  ${CMAKE_CURRENT_LIST_DIR}/compare/curves.cpp
  ${CMAKE_CURRENT_LIST_DIR}/compare/plastic_zone.cpp
  ${CMAKE_CURRENT_LIST_DIR}/compare/comparison.cpp
  ${CMAKE_CURRENT_LIST_DIR}/compare/checks.cpp)
target_include_directories(cermet_compare PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(cermet_compare PUBLIC cermet_mixture PRIVATE cermet_warnings)

if(TARGET cermet_fe_light AND TARGET cermet-fe)
  add_library(cermet_pipeline STATIC
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/config.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/scene_text.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/jobs.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/stage_store.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/derived_inputs.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/report.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pipeline/pipeline.cpp)
  target_include_directories(cermet_pipeline PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(cermet_pipeline PUBLIC cermet_compare cermet_mca cermet_structure
                        cermet_fe_light cermet_study cermet_io PRIVATE cermet_warnings)
  cermet_add_executable(cermet-pipeline SOURCES ${CMAKE_CURRENT_LIST_DIR}/cermet_pipeline.cpp
                        LIBS cermet_pipeline cermet_cli)
  add_dependencies(cermet-pipeline cermet-structure cermet-mca cermet-fe)
endif()
