# sphworks::parallel — MPI domain decomposition, halo exchange, migration, load balance; no
# physics (design §3; docs/parallel.md).
add_library(sphworks_parallel)
add_library(sphworks::parallel ALIAS sphworks_parallel)
target_include_directories(sphworks_parallel PUBLIC include)
target_link_libraries(sphworks_parallel
  PUBLIC sphworks::spatial sphworks::core MPI::MPI_CXX
  PRIVATE sphworks::options)

# --- decomposition: weighted recursive coordinate bisection of the cell grid, owner lookup ---
target_sources(sphworks_parallel PRIVATE src/decomposition.cpp)

# --- halo: migration to new owners, ghosts of the neighbours, refreshes between stages ---
target_sources(sphworks_parallel PRIVATE src/halo.cpp)
