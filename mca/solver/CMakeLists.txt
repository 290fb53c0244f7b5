# The MCA solver library: automata on a hexagonal packing, pairs, many-body forces, plasticity,
# fracture, contacts, rigid bodies, the time step and its observers.
add_library(cermet_mca
  src/bending_gauges.cpp
  src/checkpoint.cpp
  src/boundary_stress.cpp
  src/effects.cpp
  src/interface_metrics.cpp
  src/kernel_material.cpp
  src/lattice_report.cpp
  src/load_program.cpp
  src/mass_scaling.cpp
  src/model.cpp
  src/parameters.cpp
  src/pictures.cpp
  src/run.cpp
  src/run_scene.cpp
  src/scenario_bending.cpp
  src/scenario_uniaxial.cpp
  src/snapshot_writer.cpp
  src/solver.cpp
  src/stability.cpp
  src/stages/automaton_update.cpp
  src/stages/contacts.cpp
  src/stages/cylinders.cpp
  src/stages/integration.cpp
  src/stages/lattice_kernels.cpp
  src/stages/lattice_runs.cpp
  src/stages/neighbour_lists.cpp
  src/state.cpp
  src/uniaxial.cpp
  src/velocity_program.cpp
  src/wavefront.cpp)
# The time step's remaining loops gather automaton data through pair indices. Auto-vectorised
# (AVX-512 gathers) they ran 1.2-2x slower than scalar on this machine's CPU (pair update 0.97 s vs
# 0.53 s, 1000 steps of 118 322 pairs, cermet-mca --bench), so solver.cpp and the stages that loop
# through indices are compiled scalar; the lattice stages (src/stages/lattice_kernels.cpp) loop
# over unit-stride runs and are vectorised.
set_source_files_properties(src/solver.cpp src/stages/automaton_update.cpp src/stages/contacts.cpp
                            src/stages/cylinders.cpp src/stages/integration.cpp
                            src/stages/neighbour_lists.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")
target_include_directories(cermet_mca PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(cermet_mca PROPERTIES EXPORT_NAME mca)
target_link_libraries(cermet_mca PUBLIC cermet_mixture cermet_structure PRIVATE OpenMP::OpenMP_CXX cermet::hdf5 cermet_warnings
                      cermet_kernel_flags)
