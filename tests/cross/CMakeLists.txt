# ctest cross-validation: the MCA against the FE on the same phase maps, through the
# pipeline users run: one run of the main job (data/scenes/default.ini, elastic-plastic) sets up
# the outputs, one run of the same scene with effects.plasticity = false the elastic ones; each
# check of their comparison stages is then its own test, so a failure names the check, its value
# and its tolerance.
if(NOT TARGET cermet-pipeline)
  return()
endif()

set(_pipeline $<TARGET_FILE:cermet-pipeline>)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(_out_elastic ${CMAKE_CURRENT_BINARY_DIR}/out_elastic)
set(_scene ${PROJECT_SOURCE_DIR}/data/scenes/default.ini)
set(_check /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_pipeline.py)

add_test(NAME cross_pipeline_plastic
  COMMAND ${_pipeline} --quiet --scene ${_scene} --out ${_out}
          --threads 2)
set_tests_properties(cross_pipeline_plastic PROPERTIES FIXTURES_SETUP cross_outputs PROCESSORS 2
                     TIMEOUT 1500 LABELS "cross;pipeline")
# The elastic comparison: the stages up to the comparison (the report is the main job's).
add_test(NAME cross_pipeline_elastic
  COMMAND ${_pipeline} --quiet --scene ${_scene} --out ${_out_elastic} --threads 2
          --set effects.plasticity=false --set pipeline.stages=mixture,structure,mca,fe,compare)
set_tests_properties(cross_pipeline_elastic PROPERTIES FIXTURES_SETUP cross_outputs_elastic
                     PROCESSORS 2 TIMEOUT 1500 LABELS "cross;pipeline")

# name | summary | substring of the comparison checks it asserts (all that match must pass).
# The paper's narrow/wide gradient ratio (>= 1.5) is reported in the report, not asserted here: at
# the default resolution (d = 0.6 um, FE grid 0.5 um, derivative length 0.6 um) ideal fields, a
# step against a 0.8 um ramp, give only 1.49-1.51 (docs/theory/interface-gradient.md section 5),
# so the check cannot tell the model's physics from the resolution; in the elastic-plastic state
# both solvers put it below 1 (measured: MCA 0.63, FE 0.98, while the two sigma_int maps agree to
# 3-6 % L2; README, known limitations).
set(_checks
  "plastic_l2_narrow|out|sigma_int relative L2, MCA vs FE, narrow"
  "plastic_correlation_narrow|out|sigma_int Pearson correlation, MCA vs FE, narrow"
  "plastic_l2_wide|out|sigma_int relative L2, MCA vs FE, wide"
  "plastic_correlation_wide|out|sigma_int Pearson correlation, MCA vs FE, wide"
  "plastic_zone_overlap|out|plastic zone intersection over union"
  "plastic_load|out|mandrel force at the comparison angle"
  "rve_modulus|out|RVE effective Young's modulus"
  "rve_hardening_slope|out|RVE hardening slope"
  "multiscale_stiffness|out|multiscale bending stiffness"
  "elastic_l2|out_elastic|sigma_int relative L2"
  "elastic_correlation|out_elastic|sigma_int Pearson correlation"
  "elastic_load|out_elastic|mandrel force at the comparison angle")
set(_check_tests cross_report_offline)
foreach(entry ${_checks})
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 dir)
  list(GET entry 2 pattern)
  list(APPEND _check_tests cross_${name})
  add_test(NAME cross_${name}
           COMMAND ${_check} checks ${CMAKE_CURRENT_BINARY_DIR}/${dir}/summary.json "${pattern}")
  if(dir STREQUAL "out")
    set(_fixture cross_outputs)
  else()
    set(_fixture cross_outputs_elastic)
  endif()
  set_tests_properties(cross_${name} PROPERTIES FIXTURES_REQUIRED ${_fixture} LABELS "cross")
endforeach()

# The report opens offline: every picture embedded, no external script, style sheet or font.
add_test(NAME cross_report_offline COMMAND ${_check} offline ${_out}/summary.json)
set_tests_properties(cross_report_offline PROPERTIES FIXTURES_REQUIRED cross_outputs LABELS "cross")

# The MCA snapshots and the FE fields open together in ParaView: one time axis (the bending
# angle), SI names, shared FE nodes, the grid's XDMF, plastic strain >= 0; with ParaView's own
# reader where python3-paraview is installed (docs/theory/fe-output.md).
add_test(NAME cross_paraview_outputs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.py ${_out} --angle 3.5)
set_tests_properties(cross_paraview_outputs PROPERTIES FIXTURES_REQUIRED cross_outputs
                     LABELS "cross")
list(APPEND _check_tests cross_paraview_outputs)

# Reuse: unchanged inputs reuse every stage; a changed comparison key reruns compare and report
# only (the stages after it), not the simulations before it.
add_test(NAME cross_pipeline_reuse
  COMMAND ${CMAKE_COMMAND} -DPIPELINE=${_pipeline} -DSCENE=${_scene} -DOUT=${_out}
          -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/check_pipeline.py
          -P ${CMAKE_CURRENT_SOURCE_DIR}/reuse.cmake)
set_tests_properties(cross_pipeline_reuse PROPERTIES FIXTURES_REQUIRED cross_outputs
                     LABELS "cross;pipeline" TIMEOUT 600)
# It rewrites the outputs the checks read: run it after them.
# (the list is built with the checks, so that a renamed check cannot race it).
set_tests_properties(cross_pipeline_reuse PROPERTIES DEPENDS "${_check_tests}")

# Resume: an MCA run stopped at its checkpoint (exit 75) continues on the next pipeline run, and
# its outputs are the uninterrupted pipeline's byte for byte (the tiny scene: seconds).
add_test(NAME cross_pipeline_resume
  COMMAND ${CMAKE_COMMAND} -DPIPELINE=${_pipeline}
          -DSCENE=${PROJECT_SOURCE_DIR}/data/scenes/study_tiny.ini
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_resume
          -P ${CMAKE_CURRENT_SOURCE_DIR}/resume.cmake)
set_tests_properties(cross_pipeline_resume PROPERTIES LABELS "cross;pipeline" TIMEOUT 300)

# Bad input stops before any stage runs: exit 2, one line naming the key, nothing written.
cermet_add_cli_test(pipeline_unknown_stage EXPECT_EXIT 2
  COMMAND ${_pipeline} --quiet --scene ${_scene} --set pipeline.stages=mca,fea
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_bad LABELS pipeline)
cermet_add_cli_test(pipeline_rve_window_outside EXPECT_EXIT 2
  COMMAND ${_pipeline} --quiet --scene ${_scene} --set rve.window_um=120,2,20,20
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_bad LABELS pipeline)
# A material file that is a device or a folder is found while the stages are planned, after the
# output folder was made: the run removes the folder it made (io/input_file.hpp).
cermet_add_cli_test(pipeline_material_is_a_device EXPECT_EXIT 2
  COMMAND ${_pipeline} --quiet --scene ${_scene} --set materials.binder=/dev/null
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_bad LABELS pipeline)
cermet_add_cli_test(pipeline_material_is_a_folder EXPECT_EXIT 2
  COMMAND ${_pipeline} --quiet --scene ${_scene} --set materials.ceramic=${CMAKE_CURRENT_BINARY_DIR}
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_bad LABELS pipeline)
add_test(NAME pipeline_bad_input_leaves_nothing
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/out_bad -DABSENT=1 -P ${PROJECT_SOURCE_DIR}/tests/fe/expect_empty.cmake)
set_tests_properties(pipeline_bad_input_leaves_nothing PROPERTIES LABELS "pipeline"
  DEPENDS "pipeline_unknown_stage;pipeline_rve_window_outside;pipeline_material_is_a_device;pipeline_material_is_a_folder")
