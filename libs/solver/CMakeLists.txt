# sphworks::solver — the time loop of the schemes built from sph operators (WCSPH, ISPH), probes,
# forces per body, snapshots, checkpoints (design §3; docs/wcsph.md, docs/architecture.md).
add_library(sphworks_solver)
add_library(sphworks::solver ALIAS sphworks_solver)
target_include_directories(sphworks_solver PUBLIC include)
target_link_libraries(sphworks_solver
  PUBLIC sphworks::sph sphworks::spatial sphworks::parallel sphworks::io sphworks::core MPI::MPI_CXX
  PRIVATE sphworks::options OpenMP::OpenMP_CXX sphworks_hypre)

# --- probes (height, pressure, velocity) and forces per body ---
target_sources(sphworks_solver PRIVATE src/probes.cpp src/body_forces.cpp)

# --- settings from the case and presets, the WCSPH scheme, the run loop ---
target_sources(sphworks_solver PRIVATE src/settings.cpp src/scheme.cpp src/wcsph.cpp src/run.cpp)

# --- open boundaries: inflow zones (buffers that create particles) and outflow zones ---
target_sources(sphworks_solver PRIVATE src/open_boundary_settings.cpp src/inflow.cpp)

# --- ISPH: the projection scheme, its pressure Poisson solve through hypre (BiCGSTAB with
# BoomerAMG or Jacobi), the MPI session it needs ---
target_sources(sphworks_solver PRIVATE src/isph.cpp src/isph_ranks.cpp src/ppe_solver.cpp src/mpi_session.cpp)

# --- across MPI ranks: the schemes' side of the decomposition (exchange, balance, agreement) ---
target_sources(sphworks_solver PRIVATE src/distribution.cpp)

# The pair loops' batched functors (wcsph_passes.hpp) vectorise only if sqrt is a plain
# instruction: errno from a negative argument (which they never pass) would be a branch per lane.
target_compile_options(sphworks_solver PRIVATE -fno-math-errno)
