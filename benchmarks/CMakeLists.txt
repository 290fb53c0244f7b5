# Benchmarks: custom targets only — never part of `all`, never a test.
#   cmake --build build --target bench-peers (and bench-state-costs, below)
# runs benchmarks/peers/run_peers.sh against this build's cermet-mca (cermet-mca, LAMMPS and YADE
# side by side, benchmarks/peers/README.md). Options of the script go in CERMET_BENCH_PEERS_ARGS, e.g.
#   cmake -DCERMET_BENCH_PEERS_ARGS="--install;--sizes;0.6;--steps;500" ...
set(CERMET_BENCH_PEERS_ARGS "" CACHE STRING
    "Arguments of benchmarks/peers/run_peers.sh for the bench-peers target (a CMake list)")
if(NOT TARGET cermet-mca)
  return()
endif()
add_custom_target(bench-peers
  COMMAND ${CMAKE_COMMAND} -E env CERMET_MCA=$<TARGET_FILE:cermet-mca>
          ${CMAKE_CURRENT_SOURCE_DIR}/peers/run_peers.sh
          --build-dir ${CMAKE_BINARY_DIR} --out ${CMAKE_BINARY_DIR}/peers ${CERMET_BENCH_PEERS_ARGS}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "cermet-mca vs LAMMPS vs YADE, three-point bending (benchmarks/peers/run_peers.sh)"
  VERBATIM)
add_dependencies(bench-peers cermet-mca)

# The cost of a yielded automaton and of a broken pair against the elastic path
# (benchmarks/state_costs/run_costs.sh; docs/theory/kernel-layout.md §6):
#   cmake --build build --target bench-state-costs
add_custom_target(bench-state-costs
  COMMAND ${CMAKE_COMMAND} -E env CERMET_MCA=$<TARGET_FILE:cermet-mca>
          ${CMAKE_CURRENT_SOURCE_DIR}/state_costs/run_costs.sh --out ${CMAKE_BINARY_DIR}/state_costs
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "cermet-mca: yielded automata and broken pairs against the elastic path"
  VERBATIM)
add_dependencies(bench-state-costs cermet-mca)
