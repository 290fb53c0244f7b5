# cermet-study: plans, tables, reuse, the convergence choice and the paper's claims (unit, synthetic
# data); sweep, convergence and claims end to end on the tiny scene or synthetic tables; the MPI
# sweep against the serial one.
cermet_add_gtest(test_study_unit
  SOURCES test_study_plan.cpp test_study_table.cpp test_study_convergence.cpp test_study_rate.cpp
          test_study_statistics.cpp test_study_claims.cpp
  LIBS cermet_study
  LABELS unit study)

cermet_add_gtest(test_study_cli
  SOURCES test_study_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli study
  TIMEOUT 240)
add_dependencies(test_study_cli cermet-study)
cermet_add_cli_test(study_help COMMAND $<TARGET_FILE:cermet-study> --help LABELS study)

# mpirun -np 2 against the serial sweep. A plain add_test (not discovered) so that the test's
# ENVIRONMENT can carry what OpenMPI needs to start as root in containers and CI.
add_executable(test_study_mpi test_study_mpi.cpp)
target_link_libraries(test_study_mpi PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main cermet_warnings)
target_compile_definitions(test_study_mpi PRIVATE CERMET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           CERMET_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           CERMET_MPIEXEC="${MPIEXEC_EXECUTABLE}")
set_target_properties(test_study_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(test_study_mpi cermet-study)
add_test(NAME study_mpi_sweep_equals_serial COMMAND test_study_mpi)
set_tests_properties(study_mpi_sweep_equals_serial PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  LABELS "cli;study;mpi" TIMEOUT 240)

# The paper-study driver end to end on a miniature study (tiny scene, 2 seeds, 8 runs): figures,
# tables, claims, its intervals against a hand computation, its cost table, reuse, bad input.
add_test(NAME paper_study_smoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_study.py
                 ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/tests/paper_study_smoke)
set_tests_properties(paper_study_smoke PROPERTIES LABELS "cli;study" TIMEOUT 300)
