# sphworks::io — HDF5 particle-set and surface-set files, VTK XML writers, CSV, case files.
# VTK headers are slow to compile: they stay in src/vtk_writer.cpp only.
add_library(sphworks_io)
add_library(sphworks::io ALIAS sphworks_io)
target_include_directories(sphworks_io PUBLIC include)
target_link_libraries(sphworks_io
  PUBLIC sphworks::core
  PRIVATE sphworks::options sphworks_hdf5 tomlplusplus::tomlplusplus ${VTK_LIBRARIES})

target_sources(sphworks_io PRIVATE src/atomic_file.cpp src/file_info.cpp)

# --- particle and surface files, VTK writers ---
target_sources(sphworks_io PRIVATE src/hdf5_util.cpp src/particle_file.cpp src/surface_file.cpp
  src/vtk_writer.cpp)

# --- case files and the parameter table ---
target_sources(sphworks_io PRIVATE src/parameters.cpp src/case_parameters.cpp src/case_parameters_parts.cpp src/case_file.cpp src/froude_scale.cpp
  src/point_list.cpp src/key_record.cpp)

# --- solver outputs: XDMF, CSV series, checkpoints ---
target_sources(sphworks_io PRIVATE src/xdmf.cpp src/csv_series.cpp src/checkpoint_file.cpp)

# --- collective (MPI-IO) particle files and checkpoints ---
# The public header includes mpi.h, which in C++ pulls in Open MPI's C++ bindings: MPI_CXX.
target_sources(sphworks_io PRIVATE src/collective_file.cpp src/mpi_agree.cpp)
target_link_libraries(sphworks_io PUBLIC MPI::MPI_CXX)
