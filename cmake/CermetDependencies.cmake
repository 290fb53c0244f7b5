# All dependencies are Debian packages (scripts/install-deps.sh installs them).
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

# One HDF5 in the whole build: the OpenMPI flavour that Debian's deal.II links. Its hdf5.h includes
# mpi.h (H5_HAVE_PARALLEL), hence the MPI dependency of the imported target.
set(_cermet_hdf5_root /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/hdf5/openmpi)
find_path(CERMET_HDF5_INCLUDE_DIR hdf5.h PATHS /usr/include/hdf5/openmpi ${_cermet_hdf5_root}/include
          NO_DEFAULT_PATH REQUIRED)
find_library(CERMET_HDF5_LIBRARY hdf5 PATHS ${_cermet_hdf5_root} ${_cermet_hdf5_root}/lib
             NO_DEFAULT_PATH REQUIRED)
add_library(cermet_hdf5 INTERFACE)
target_include_directories(cermet_hdf5 SYSTEM INTERFACE ${CERMET_HDF5_INCLUDE_DIR})
target_link_libraries(cermet_hdf5 INTERFACE ${CERMET_HDF5_LIBRARY} MPI::MPI_C)
add_library(cermet::hdf5 ALIAS cermet_hdf5)
set_target_properties(cermet_hdf5 PROPERTIES EXPORT_NAME hdf5)
# Its version, for the provenance block of every summary (mixture/src/io/build_info.cpp).
file(STRINGS ${CERMET_HDF5_INCLUDE_DIR}/H5public.h _cermet_h5_vers
     REGEX "^#define H5_VERS_(MAJOR|MINOR|RELEASE)[ \t]+[0-9]+")
string(REGEX REPLACE ".*H5_VERS_MAJOR[ \t]+([0-9]+).*H5_VERS_MINOR[ \t]+([0-9]+).*H5_VERS_RELEASE[ \t]+([0-9]+).*"
       "\\1.\\2.\\3" CERMET_HDF5_VERSION "${_cermet_h5_vers}")
message(STATUS "cermet: HDF5 ${CERMET_HDF5_VERSION} (OpenMPI flavour) ${CERMET_HDF5_LIBRARY}")

if(CERMET_BUILD_FE)
  find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
  message(STATUS "cermet: deal.II ${DEAL_II_PACKAGE_VERSION} (${DEAL_II_BUILD_TYPE})")
endif()

if(CERMET_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
endif()
