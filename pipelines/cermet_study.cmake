# cermet-study: sweeps and convergence studies over scenes (pipelines/study/), MPI-parallel over
# runs; plots by the matplotlib scripts in pipelines/report/.
add_library(cermet_study STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/study/plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/statistics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/claims.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/execute.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/convergence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/rate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/plots.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_session.cpp)
target_include_directories(cermet_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cermet_study PUBLIC cermet_mca cermet_structure cermet_io MPI::MPI_CXX
                      PRIVATE Boost::headers cermet_warnings)
target_compile_definitions(cermet_study PRIVATE
                           CERMET_REPORT_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/report")

cermet_add_executable(cermet-study SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cermet_study.cpp
                      LIBS cermet_study cermet_cli)

# The seed paper's study at the scenes' resolution: the 7 interface strength ratios at one seed,
# then narrow vs wide at ratio 0.7 (the narrow run is reused from the first sweep). Not in `all`
# and not a test: the scenes run at the paper's 0.4 m/s (data/results/rate/README.md), about
# 2.5 h of one core at d = 0.6 um (the 4 m/s screening run of data/results/study-default took
# 9 min on 2 ranks).
set(CERMET_STUDY_OUT ${CMAKE_BINARY_DIR}/study-default CACHE PATH "Output folder of the study-default target")
# Ranks of the study: 1 runs it serially. With 2 or more it goes through mpirun (OpenMPI refuses to
# run as root unless OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 are in the
# caller's environment: that is the caller's decision, not the build's).
set(CERMET_STUDY_RANKS 1 CACHE STRING "MPI ranks of the study-default target (1: no mpirun)")
find_program(CERMET_MPIEXEC NAMES mpirun mpiexec)
set(_study_launch)
if(CERMET_MPIEXEC AND CERMET_STUDY_RANKS GREATER 1)
  set(_study_launch ${CERMET_MPIEXEC} -np ${CERMET_STUDY_RANKS})
endif()
add_custom_target(study-default
  COMMAND ${_study_launch} $<TARGET_FILE:cermet-study> sweep
          --scene ${PROJECT_SOURCE_DIR}/data/scenes/study_interface_strength.ini
          --vary interface.strength_ratio=0.5,0.7,1.0,1.3,1.6,2.0,2.5 --seeds 1
          --out ${CERMET_STUDY_OUT}/interface_strength
  COMMAND ${_study_launch} $<TARGET_FILE:cermet-study> sweep
          --scene ${PROJECT_SOURCE_DIR}/data/scenes/study_wide_vs_narrow.ini
          --vary interface.kind=narrow,wide
          --out ${CERMET_STUDY_OUT}/wide_vs_narrow
          --reuse-from ${CERMET_STUDY_OUT}/interface_strength
  DEPENDS cermet-study
  USES_TERMINAL
  COMMENT "The seed paper's interface study (Fig. 6; wide vs narrow) into ${CERMET_STUDY_OUT}")
