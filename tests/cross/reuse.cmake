# Reruns the pipeline of cross_pipeline_plastic: first unchanged (every stage reused), then with a
# new smoothing length (compare and report rerun, the simulations are reused).
foreach(var PIPELINE SCENE OUT CHECK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "reuse.cmake: -D${var}= missing")
  endif()
endforeach()
function(run_and_check stages)
  execute_process(COMMAND ${PIPELINE} --quiet --scene ${SCENE}
                          ${ARGN} --out ${OUT} --threads 2 RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cermet-pipeline ${ARGN}: exit ${rc}")
  endif()
  execute_process(COMMAND /usr/bin/python3 ${CHECK} reused ${OUT}/summary.json "${stages}"
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "reuse check failed after cermet-pipeline ${ARGN}")
  endif()
endfunction()
run_and_check("")
run_and_check("compare,report" --set compare.smoothing_length_d=2.5)
# Back to the original inputs: compare and report again, the simulations still reused.
run_and_check("compare,report")
