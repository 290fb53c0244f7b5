# cermet — movable-cellular-automaton fracture of TiC–NiCr cermets, with deal.II verification.
cmake_minimum_required(VERSION 3.25)

# deal.II defaults to Debug (25–45x slower); everything here is configured Release unless asked.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

project(cermet VERSION 0.1.0 DESCRIPTION "MCA fracture of metal-ceramic composites" LANGUAGES C CXX)

# deal.II's flags are C++17; the whole project stays C++17 so that shared headers compile everywhere.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Installed layout (cmake --install): programs in bin/, libraries and their CMake package
# (find_package(cermet), targets cermet::*) in lib/, headers in include/, the materials, scenes and
# report scripts in share/cermet/ — found by the programs relative to themselves.
include(GNUInstallDirs)
set(CERMET_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/cermet)

option(CERMET_BUILD_FE "Build the deal.II verification module (fe_verify/, cermet-fe)" ON)
option(CERMET_BUILD_TESTS "Build the GoogleTest suites and register them with ctest" ON)
option(CERMET_NATIVE "Compile hot kernels for this CPU (-march=native)" ON)

include(cmake/CermetDependencies.cmake)
include(cmake/CermetTargets.cmake)

enable_testing()

add_subdirectory(mixture)
add_subdirectory(mca)
if(CERMET_BUILD_FE)
  add_subdirectory(fe_verify)
endif()
add_subdirectory(pipelines)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)  # bench-peers: a custom target, not in all, not a test
endif()
include(cmake/CermetInstall.cmake)
if(CERMET_BUILD_TESTS)
  add_subdirectory(tests)
endif()
