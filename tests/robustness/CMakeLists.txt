# Failures of the environment rather than of the input: an output that cannot be written (an
# injected HDF5 write failure in every program, a real full disk on small tmpfs mounts) and a
# killed pipeline (its children go with it); and the error messages themselves (one bounded line,
# the key named, the nearest key suggested). Scripts that run the built programs.
if(NOT TARGET cermet-pipeline OR NOT TARGET cermet-fe)
  return()
endif()
set(_py /usr/bin/python3)
set(_bin ${CMAKE_BINARY_DIR}/bin)
add_test(NAME robustness_write_failure_injected
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/write_failures.py injected --bin ${_bin})
# Mounts tmpfs: root only; reports itself skipped (77) elsewhere.
add_test(NAME robustness_full_disk
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/write_failures.py full_disk --bin ${_bin})
add_test(NAME robustness_killed_pipeline
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/killed_pipeline.py --bin ${_bin})
add_test(NAME robustness_messages
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/messages.py --bin ${_bin})
set_tests_properties(robustness_write_failure_injected robustness_full_disk
                     robustness_killed_pipeline robustness_messages
                     PROPERTIES LABELS "cli;robustness" TIMEOUT 600 SKIP_RETURN_CODE 77)
