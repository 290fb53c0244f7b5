cermet_add_gtest(test_mca_physics
  SOURCES test_patch.cpp test_energy.cpp test_uniaxial.cpp test_robustness.cpp test_bending.cpp
          test_dissipation.cpp test_load_points.cpp test_interface_metrics.cpp
          test_kernel_layout.cpp test_mass_scaling.cpp
  LIBS cermet_mca
  LABELS unit mca
  # The thread test runs two threads while ctest -j2 runs another test beside it: spinning
  # OpenMP waits would fight over the two cores (measured 149 s instead of 9 s when loaded).
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# Load programs: program text, holds, load-hold-unload and bending unload, step loads.
cermet_add_gtest(test_mca_load_programs
  SOURCES test_load_programs.cpp
  LIBS cermet_mca
  LABELS unit mca
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The time step's stability limit and the scenes the solver refuses.
cermet_add_gtest(test_mca_stability
  SOURCES test_stability.cpp
  LIBS cermet_mca
  LABELS unit mca)

cermet_add_gtest(test_mca_wavefront
  SOURCES test_wavefront.cpp
  LIBS cermet_mca
  LABELS unit mca
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

cermet_add_gtest(test_mca_cli
  SOURCES test_mca_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli mca)
add_dependencies(test_mca_cli cermet-mca)
cermet_add_cli_test(mca_help COMMAND $<TARGET_FILE:cermet-mca> --help LABELS mca)

# Pictures of the automata (crack pattern, stress intensity), rendered and read back as PNG.
cermet_add_gtest(test_mca_pictures
  SOURCES test_pictures.cpp
  LIBS cermet_mca
  LABELS unit mca)
# The kernel-layout test reads the solver's private run detection.
target_include_directories(test_mca_physics PRIVATE ${PROJECT_SOURCE_DIR}/mca/solver/src)

# The lattice in the outputs: the summary's lattice block and the snapshots' reference positions.
cermet_add_gtest(test_mca_lattice
  SOURCES test_lattice_outputs.cpp
  LIBS cermet_mca cermet::hdf5
  LABELS mca cli)
add_dependencies(test_mca_lattice cermet-mca)

# Checkpoint and restart: a run stopped at step k (or by SIGTERM) and continued with --restart
# writes the uninterrupted run's files byte for byte (bending through breaks on 1 and 2 threads,
# uniaxial); checkpoints of another scene, build or format are refused (exit 2).
cermet_add_gtest(test_mca_checkpoint
  SOURCES test_checkpoint.cpp
  LIBS cermet_mca cermet::hdf5
  LABELS mca cli
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
add_dependencies(test_mca_checkpoint cermet-mca)
# Automaton stresses at a curved free boundary: the first row around a hole against Kirsch/Lamé.
cermet_add_gtest(test_mca_boundary_stress
  SOURCES test_boundary_stress.cpp
  LIBS cermet_mca
  LABELS unit mca)
# The stages of the time step one by one, against hand-computed values (reads the solver's
# private stage headers).
cermet_add_gtest(test_mca_stages
  SOURCES test_stages.cpp
  LIBS cermet_mca
  LABELS unit mca)
target_include_directories(test_mca_stages PRIVATE ${PROJECT_SOURCE_DIR}/mca/solver/src)
