# Benchmarks (label bench): run with ctest -L bench, see docs/performance.md.

# Inside classification of lattice nodes (sphworks::geometry, CGAL): nodes/s, 1 and 2 threads.
add_executable(bench_classify bench_classify.cpp)
target_link_libraries(bench_classify PRIVATE sphworks::geometry sphworks::options)
add_test(NAME bench_classify COMMAND bench_classify)
set_tests_properties(bench_classify PROPERTIES LABELS bench TIMEOUT 1800)

# Wall particles generated per second (sphworks::geometry::generate_walls, 1M-triangle surfaces).
add_executable(bench_walls bench_walls.cpp)
target_link_libraries(bench_walls PRIVATE sphworks::geometry sphworks::options)
add_test(NAME bench_walls COMMAND bench_walls)
set_tests_properties(bench_walls PROPERTIES LABELS bench TIMEOUT 1800)

# Neighbour search and pair loop (sphworks::spatial) on a pure-fluid block: rebuild time, pairs/s,
# and the WCSPH two-term floor in particle-steps/s, 1 and 2 threads. sphworks::sph for the kernels
# (the bench only; the spatial library does not link it).
add_executable(bench_neighbours bench_neighbours.cpp)
target_link_libraries(bench_neighbours PRIVATE sphworks::spatial sphworks::sph sphworks::options)
add_test(NAME bench_neighbours COMMAND bench_neighbours)
set_tests_properties(bench_neighbours PROPERTIES LABELS bench TIMEOUT 1800)

# The solver on SPHERIC test 2 through the executables (WCSPH issue, bench items 1 and 2).
add_test(NAME bench_solve_dualsphysics
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_solve_spheric.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} dualsphysics)
set_tests_properties(bench_solve_dualsphysics PROPERTIES LABELS bench TIMEOUT 7200)
add_test(NAME bench_solve_seed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_solve_spheric.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} seed)
set_tests_properties(bench_solve_seed PROPERTIES LABELS bench TIMEOUT 7200)
add_test(NAME bench_solve_memory
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_solve_memory.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} dualsphysics)
set_tests_properties(bench_solve_memory PROPERTIES LABELS bench TIMEOUT 1800)

# The spillway's `paper` variant (dr = 0.2 m) set up by sph-run, a short solve, the projected
# time of 16 s of flow (issue 9, bench item).
add_test(NAME bench_spillway_paper
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_spillway_paper.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_spillway_paper PROPERTIES LABELS bench TIMEOUT 7200)

# One snapshot of ~1 M fluid particles to its free surface (sph-post surface's library path),
# time per phase on 2 and 1 threads; fails over 10 s on 2 threads.
add_executable(bench_free_surface bench_free_surface.cpp)
target_link_libraries(bench_free_surface PRIVATE sphworks::post sphworks::io sphworks::options)
add_test(NAME bench_free_surface COMMAND bench_free_surface)
set_tests_properties(bench_free_surface PROPERTIES LABELS bench TIMEOUT 1800)

# sph-solve across MPI ranks at the paper's spacing: strong scaling 1 -> 2 ranks, 2 ranks x 1
# thread against 1 rank x 2 threads, the halo's bytes and waits on 2-4 ranks (issue 5).
add_test(NAME bench_mpi_scaling
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_mpi_scaling.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_mpi_scaling PROPERTIES LABELS bench TIMEOUT 7200)

# ISPH at the paper's spacing on 1 rank x 2 threads and 2 ranks x 1 thread: seconds per step,
# the pressure solve's share, the projected time of the paper's 6 s (issue 6).
add_test(NAME bench_isph_paper
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_isph_paper.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_isph_paper PROPERTIES LABELS bench TIMEOUT 3600)
