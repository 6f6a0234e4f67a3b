# Every dependency through find_package, Debian 12 packages (see scripts/setup.sh).
#
# HDF5: the solver writes collectively through MPI-IO, so sphworks links Debian's openmpi
# flavour of HDF5. VTK and GDAL link the serial flavour; Debian versions their symbols so the
# two live in one process. FindHDF5 would pick the serial one unless told.
set(HDF5_PREFER_PARALLEL ON)
if(NOT HDF5_ROOT AND EXISTS /usr/lib/x86_64-linux-gnu/hdf5/openmpi)
  set(HDF5_ROOT /usr/lib/x86_64-linux-gnu/hdf5/openmpi)
endif()

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "sphworks needs the parallel (openmpi) HDF5: install libhdf5-openmpi-dev")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(GDAL REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# sph-run: its manifest (JSON) and the SHA-256 of the inputs it records.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# gmsh ships no CMake package in Debian: library and header by hand.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(sphworks_gmsh INTERFACE)
target_include_directories(sphworks_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(sphworks_gmsh INTERFACE ${GMSH_LIBRARY})

# Versions of the libraries without a CMake package, for the run manifests (core/version).
file(STRINGS ${GMSH_INCLUDE_DIR}/gmsh.h _gmsh_version REGEX "define GMSH_API_VERSION \"")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" SPHWORKS_GMSH_VERSION "${_gmsh_version}")

# hypre: Debian's libhypre-dev (openmpi, 32-bit global row numbers, no OpenMP) ships no CMake
# package: library and header by hand. The ISPH pressure Poisson solve (solver/ppe_solver).
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
add_library(sphworks_hypre INTERFACE)
target_include_directories(sphworks_hypre SYSTEM INTERFACE ${HYPRE_INCLUDE_DIR})
target_link_libraries(sphworks_hypre INTERFACE ${HYPRE_LIBRARY} MPI::MPI_C)
file(STRINGS ${HYPRE_INCLUDE_DIR}/HYPRE_config.h _hypre_version REGEX "define HYPRE_RELEASE_VERSION ")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" SPHWORKS_HYPRE_VERSION "${_hypre_version}")

# VTK: only the modules that sphworks uses (writers and readers of the XML formats).
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage FiltersCore)

# Parallel HDF5 as one imported target, its headers marked SYSTEM.
add_library(sphworks_hdf5 INTERFACE)
target_include_directories(sphworks_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(sphworks_hdf5 INTERFACE ${HDF5_C_LIBRARIES} MPI::MPI_C)
target_compile_definitions(sphworks_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})

if(SPHWORKS_TESTS)
  find_package(GTest REQUIRED)
endif()
