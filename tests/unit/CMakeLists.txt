# Unit tests per module.
sphworks_test(test_core SOURCES core/test_particle_set.cpp core/test_error.cpp core/test_progress.cpp
              LIBS sphworks::core)

# --- io: particle and surface files, VTK writers ---
sphworks_test(test_io_files
  SOURCES io/test_particle_file.cpp io/test_surface_file.cpp io/test_vtk_writer.cpp
  LIBS sphworks::io sphworks_hdf5 ${VTK_LIBRARIES})

# --- io: case files ---
sphworks_test(test_case_file SOURCES io/test_case_file.cpp LIBS sphworks::io)

# --- geometry: import ---
# Writers of geometry files (STL, OBJ, PLY, STEP via gmsh, ESRI grid, GeoTIFF via GDAL), shared
# by every test that needs input geometry.
add_library(sphworks_geometry_test_files STATIC geometry/test_files.cpp)
target_include_directories(sphworks_geometry_test_files PUBLIC geometry)
target_link_libraries(sphworks_geometry_test_files PUBLIC GDAL::GDAL sphworks_gmsh sphworks::core
                      PRIVATE sphworks::options)
sphworks_test(test_geometry_import
  SOURCES geometry/test_mesh_import.cpp geometry/test_dem_import.cpp geometry/test_primitives.cpp
    geometry/test_spillway.cpp
  LIBS sphworks::geometry sphworks_geometry_test_files GDAL::GDAL sphworks_gmsh)

# --- geometry: CGAL, lattice fill ---
sphworks_test(test_geometry_fill
  SOURCES geometry/test_mesh_repair.cpp geometry/test_fill.cpp
  LIBS sphworks::geometry sphworks_geometry_test_files)

# --- sph: kernels ---
sphworks_test(test_sph_kernels SOURCES sph/test_kernels.cpp LIBS sphworks::sph)

# --- geometry: walls ---
sphworks_test(test_geometry_walls SOURCES geometry/test_wall_sampling.cpp geometry/test_wall_completeness.cpp
  LIBS sphworks::geometry sphworks::sph)
sphworks_test(test_geometry_walls_lattice SOURCES geometry/test_wall_lattice.cpp
  LIBS sphworks::geometry sphworks::sph)
sphworks_test(test_geometry_walls_curved SOURCES geometry/test_wall_curved.cpp
  LIBS sphworks::geometry)

# --- spatial: cell list, pair iteration ---
sphworks_test(test_spatial SOURCES spatial/test_cell_grid.cpp spatial/test_pair_loop.cpp
          spatial/test_cell_grid_window.cpp
  LIBS sphworks::spatial)

# --- sph: WCSPH terms ---
sphworks_test(test_sph_wcsph SOURCES sph/test_wcsph_terms.cpp
  LIBS sphworks::sph sphworks::spatial)

# --- post: wall crossings ---
sphworks_test(test_post_wall_crossing SOURCES post/test_wall_crossing.cpp LIBS sphworks::post)
sphworks_test(test_post_run_folder SOURCES post/test_run_folder.cpp post/test_run_summary.cpp
              LIBS sphworks::post sphworks::io)
sphworks_test(test_post_plot SOURCES post/test_plot.cpp LIBS sphworks::post sphworks::io)
sphworks_test(test_post_free_surface SOURCES post/test_free_surface.cpp
  LIBS sphworks::post sphworks::solver sphworks::io ${VTK_LIBRARIES})
sphworks_test(test_post_maps_unit SOURCES post/test_pressure_map.cpp post/test_discharge.cpp
  post/test_jet.cpp
  LIBS sphworks::post sphworks::geometry sphworks::io ${VTK_LIBRARIES})

# --- solver: probes, forces per body ---
sphworks_test(test_solver_probes SOURCES solver/test_probes.cpp solver/test_body_forces.cpp
  solver/test_settings.cpp solver/test_inflow.cpp solver/test_wall_constraint.cpp
  LIBS sphworks::solver)
target_include_directories(test_solver_probes PRIVATE ${PROJECT_SOURCE_DIR}/libs/solver/src)

# --- io: solver outputs (XDMF index, CSV series, checkpoints) ---
sphworks_test(test_io_solver_files
  SOURCES io/test_xdmf.cpp io/test_csv_series.cpp io/test_checkpoint_file.cpp
  LIBS sphworks::io sphworks_hdf5 ${VTK_LIBRARIES})

# --- io: collective (MPI-IO) particle files and checkpoints, on 1, 2 and 3 ranks ---
sphworks_test(test_io_collective
  SOURCES io/test_collective_file.cpp io/test_collective_checkpoint.cpp
  LIBS sphworks::io sphworks_hdf5 MPI::MPI_CXX)
foreach(n 2 3)
  add_test(NAME test_io_collective_${n}_ranks
    COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${n}
            $<TARGET_FILE:test_io_collective>)
  set_tests_properties(test_io_collective_${n}_ranks PROPERTIES LABELS unit TIMEOUT 300
    ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

# --- sph: optional operators (Shepard, free surface, shifting, kernel correction, Adami walls,
#     the eddy viscosity) ---
sphworks_test(test_sph_operators
  SOURCES sph/test_shepard.cpp sph/test_free_surface.cpp sph/test_shifting.cpp
          sph/test_kernel_correction.cpp sph/test_boundary_adami.cpp sph/test_eddy_viscosity.cpp
  LIBS sphworks::sph sphworks::spatial)

# --- solver: the ISPH pressure Poisson solve through hypre, the MPI session ---
sphworks_test(test_solver_ppe SOURCES solver/test_ppe_solver.cpp
  LIBS sphworks::solver sphworks_hypre MPI::MPI_CXX)
# --- solver: ISPH's pressure equation and projection on lattices (assembly, hypre, corrector) ---
sphworks_test(test_solver_isph SOURCES solver/test_isph_projection.cpp
  LIBS sphworks::solver sphworks_hypre MPI::MPI_CXX)
# --- solver: ISPH's exchanges across ranks (rows, residual, remote parents), on 1 and 3 ranks ---
sphworks_test(test_solver_isph_ranks SOURCES solver/test_isph_ranks.cpp
  LIBS sphworks::solver MPI::MPI_CXX)
target_include_directories(test_solver_isph_ranks PRIVATE ${PROJECT_SOURCE_DIR}/libs/solver/src)
add_test(NAME test_solver_isph_ranks_3_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 3
          $<TARGET_FILE:test_solver_isph_ranks>)
set_tests_properties(test_solver_isph_ranks_3_ranks PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT OMP_NUM_THREADS=1)
# The same solver tests on 2 ranks (a distributed row block per rank): mpiexec, as root with
# --allow-run-as-root, and --oversubscribe so that it also runs where fewer cores are free.
add_test(NAME test_solver_ppe_2_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
          $<TARGET_FILE:test_solver_ppe>)
set_tests_properties(test_solver_ppe_2_ranks PROPERTIES LABELS unit TIMEOUT 300
  ENVIRONMENT OMP_NUM_THREADS=1)

# --- parallel: domain decomposition (recursive coordinate bisection of the cell grid) ---
sphworks_test(test_parallel_decomposition SOURCES parallel/test_decomposition.cpp
  LIBS sphworks::parallel MPI::MPI_CXX)
# The same file on 3 ranks: items spread over the ranks give the serial result.
add_test(NAME test_parallel_decomposition_3_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 3
          $<TARGET_FILE:test_parallel_decomposition>)
set_tests_properties(test_parallel_decomposition_3_ranks PROPERTIES LABELS unit TIMEOUT 300
  ENVIRONMENT OMP_NUM_THREADS=1)

# sph-run's engine: sweeps, key records, hashing, manifests (issue 9).
sphworks_test(test_pipeline SOURCES pipeline/test_pipeline_parts.cpp
              LIBS sphworks::pipeline sphworks::io)
