# cermet-study: sweeps and convergence studies over scenes (pipelines/study/), MPI-parallel over
# runs; plots by the matplotlib scripts in pipelines/report/.
add_library(cermet_study STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/study/plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/statistics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/claims.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/compare_parts.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/execute.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/convergence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/rate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/plots.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_session.cpp)
target_include_directories(cermet_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cermet_study PUBLIC cermet_mca cermet_structure cermet_io MPI::MPI_CXX
                      PRIVATE Boost::headers cermet_warnings)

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

# The seed paper's whole study (data/scenes/paper/study.ini): Fig. 6 over seven strength ratios,
# the wide zones, the modified surface layer, the pre-fracture Fig. 8 state and the resolution of
# a wide point, each a sweep over structure seeds; then the claims and every figure into
# data/results/paper-study/. Not in `all` and not a test. Cost (README, "The paper's study"): the
# screening tier ~2.5 core-hours, the paper tier ~100 core-hours. Interrupted, it resumes: complete
# runs in CERMET_PAPER_RUNS are reused. Ranks: CERMET_STUDY_RANKS (mpirun as root needs the
# OMPI_ALLOW_RUN_AS_ROOT variables in the caller's environment).
set(CERMET_PAPER_TIER screening CACHE STRING
    "Tier of the paper-study target: screening or paper (data/scenes/paper/study.ini)")
set(CERMET_PAPER_RUNS ${PROJECT_SOURCE_DIR}/out/paper-study CACHE PATH
    "Run folders of the paper-study target (one subfolder per tier)")
find_package(Python3 COMPONENTS Interpreter)
add_custom_target(paper-study
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/pipelines/paper_study/run_paper_study.py
          --tier ${CERMET_PAPER_TIER} --ranks ${CERMET_STUDY_RANKS}
          --bin-dir $<TARGET_FILE_DIR:cermet-study> --runs ${CERMET_PAPER_RUNS}/${CERMET_PAPER_TIER}
          --results ${PROJECT_SOURCE_DIR}/data/results/paper-study
  DEPENDS cermet-study
  USES_TERMINAL
  COMMENT "The seed paper's study, tier ${CERMET_PAPER_TIER}, into data/results/paper-study")
