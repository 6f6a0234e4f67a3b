# End-to-end tests of the executables: run as a user runs them, exit codes, messages and files.
sphworks_test(test_app_mesh2particles SOURCES test_mesh2particles.cpp
              LIBS sphworks::io sphworks::geometry sphworks_geometry_test_files sphworks_hdf5
              LABELS apps TIMEOUT 300)
add_dependencies(test_app_mesh2particles sph-mesh2particles)

sphworks_test(test_app_wall SOURCES test_wall.cpp
              LIBS sphworks::io sphworks::geometry sphworks_geometry_test_files
              LABELS apps TIMEOUT 300)
add_dependencies(test_app_wall sph-wall sph-mesh2particles)

sphworks_test(test_app_post SOURCES test_post.cpp LIBS sphworks::post sphworks::io
              LABELS apps TIMEOUT 300)
add_dependencies(test_app_post sph-post sph-mesh2particles)

sphworks_test(test_app_post_surface SOURCES test_post_surface.cpp
              LIBS sphworks::io ${VTK_LIBRARIES} LABELS apps TIMEOUT 300)
add_dependencies(test_app_post_surface sph-post)

sphworks_test(test_app_solve SOURCES test_solve.cpp LIBS sphworks::io sphworks_hdf5
              LABELS apps TIMEOUT 900)
add_dependencies(test_app_solve sph-solve sph-wall sph-mesh2particles)

sphworks_test(test_app_post_maps SOURCES test_post_maps.cpp
              LIBS sphworks::io sphworks::geometry ${VTK_LIBRARIES} LABELS apps TIMEOUT 300)
add_dependencies(test_app_post_maps sph-post)

# sph-post plot: gnuplot at run time (Debian gnuplot-nox); the PNGs are read back with VTK.
sphworks_test(test_app_post_plot SOURCES test_post_plot.cpp LIBS sphworks::io VTK::IOImage
              LABELS apps TIMEOUT 300)
add_dependencies(test_app_post_plot sph-post)

# sph-solve under mpiexec: errors across ranks, open faces, refusals (issue 5).
sphworks_test(test_app_solve_mpi SOURCES test_solve_mpi.cpp LIBS sphworks::io sphworks_hdf5
              LABELS apps TIMEOUT 600)
target_compile_definitions(test_app_solve_mpi PRIVATE SPHWORKS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_app_solve_mpi sph-solve)

# sph-solve with inflow and outflow zones: the mass balance on 1 and 2 ranks, restart, bad input.
sphworks_test(test_app_solve_inflow SOURCES test_solve_inflow.cpp LIBS sphworks::io sphworks_hdf5
              LABELS apps TIMEOUT 900)
target_compile_definitions(test_app_solve_inflow PRIVATE SPHWORKS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_app_solve_inflow sph-solve sph-wall sph-mesh2particles)

# sph-run: the stages in a run folder, skipping, resuming after SIGKILL, sweeps (issue 9).
sphworks_test(test_app_run SOURCES test_run.cpp
              LIBS sphworks::io sphworks_hdf5 nlohmann_json::nlohmann_json
              LABELS apps TIMEOUT 900)
add_dependencies(test_app_run sph-run sph-solve sph-wall sph-mesh2particles sph-post)
