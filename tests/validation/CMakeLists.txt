# Validation of the physics against known answers (design §7): each test runs the pipeline (or
# the solver library) on a small case and checks a number against its reference. Label
# `validation`: part of the default suite; the long versions carry `long`; `open` marks a test of
# an acceptance item not met yet, left out of the default suite (docs/validation.md).

# --- conservation of momentum, angular momentum and mass (solver library) ---
sphworks_test(test_validation_conservation SOURCES test_conservation.cpp
  LIBS sphworks::solver LABELS validation TIMEOUT 300)
# The dynamic boundary's density floor (no tension in the walls).
sphworks_test(test_validation_dynamic_boundary SOURCES test_dynamic_boundary.cpp
  LIBS sphworks::solver LABELS validation TIMEOUT 120)

# Still water in a tank (cases/hydrostatic-tank, lattice wall layout): weight on the tank,
# p(z), velocity noise, at the issue's acceptance values (docs/validation.md "Hydrostatic tank").
sphworks_test(test_validation_hydrostatic SOURCES test_hydrostatic.cpp LIBS sphworks::io
              LABELS validation TIMEOUT 1200)
add_dependencies(test_validation_hydrostatic sph-mesh2particles sph-wall sph-solve)

# Laminar Poiseuille flow (cases/poiseuille): the laminar viscosity's factor against the parabola.
sphworks_test(test_validation_poiseuille SOURCES test_poiseuille.cpp LIBS sphworks::io
              LABELS validation TIMEOUT 1200)
add_dependencies(test_validation_poiseuille sph-mesh2particles sph-wall sph-solve)

# --- SPHERIC test 2, `ci` variant, against the MARIN data ---
sphworks_test(test_validation_spheric SOURCES test_spheric_ci.cpp
  LIBS sphworks::io sphworks_hdf5 LABELS validation TIMEOUT 1200)
add_dependencies(test_validation_spheric sph-mesh2particles sph-wall sph-solve sph-post)
# The same with ISPH: label `open` (it does not meet the numbers yet, docs/isph.md "Measured").
sphworks_test(test_validation_spheric_isph SOURCES test_spheric_ci.cpp
  LIBS sphworks::io sphworks_hdf5 LABELS open TIMEOUT 1800)
target_compile_definitions(test_validation_spheric_isph PRIVATE SPHWORKS_SPHERIC_ISPH)
add_dependencies(test_validation_spheric_isph sph-mesh2particles sph-wall sph-solve sph-post)

# --- ISPH with a quarter of eq. 25's step: the dam break stays bounded (docs/isph.md "Drops at the walls") ---
sphworks_test(test_validation_isph_small_step SOURCES test_isph_small_step.cpp LIBS sphworks::io
              LABELS validation TIMEOUT 900)
add_dependencies(test_validation_isph_small_step sph-mesh2particles sph-wall sph-solve)

# --- ISPH on still water (cases/hydrostatic-tank with solver.scheme = isph) ---
sphworks_test(test_validation_isph SOURCES test_isph.cpp LIBS sphworks::io
              LABELS validation TIMEOUT 900)
add_dependencies(test_validation_isph sph-mesh2particles sph-wall sph-solve)
# The `seed` preset against twice the limits: label `open` (docs/isph.md "Measured").
sphworks_test(test_validation_isph_seed SOURCES test_isph.cpp LIBS sphworks::io
              LABELS open TIMEOUT 900)
target_compile_definitions(test_validation_isph_seed PRIVATE SPHWORKS_ISPH_SEED)
add_dependencies(test_validation_isph_seed sph-mesh2particles sph-wall sph-solve)
# BoomerAMG's iterations at dr, dr/2 and dr/4 (variant quarter, 204k PPE rows, ~3 min): `long`.
sphworks_test(test_validation_isph_long SOURCES test_isph.cpp LIBS sphworks::io
              LABELS long TIMEOUT 3600)
target_compile_definitions(test_validation_isph_long PRIVATE SPHWORKS_ISPH_LONG)
add_dependencies(test_validation_isph_long sph-mesh2particles sph-wall sph-solve)

# --- sph-solve across MPI ranks: the same particles on 1, 2, 4 ranks, restart on 3 (SPHERIC ci) ---
sphworks_test(test_validation_mpi SOURCES test_mpi_spheric.cpp
  LIBS sphworks::solver sphworks::io sphworks_hdf5 LABELS validation TIMEOUT 1200)
target_compile_definitions(test_validation_mpi PRIVATE SPHWORKS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_validation_mpi sph-mesh2particles sph-wall sph-solve)
# The probes to t = 1.0 s on 1, 2 and 4 ranks (H2, H4 within 1 mm, P1 within 5 %): label `long`.
sphworks_test(test_validation_mpi_long SOURCES test_mpi_spheric.cpp
  LIBS sphworks::solver sphworks::io sphworks_hdf5 LABELS long TIMEOUT 3600)
target_compile_definitions(test_validation_mpi_long PRIVATE SPHWORKS_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                           SPHWORKS_MPI_LONG)
add_dependencies(test_validation_mpi_long sph-mesh2particles sph-wall sph-solve)

# --- open boundaries: a steady channel fed by a velocity inlet (WCSPH, ISPH), a constant-head
# reservoir over a weir (cases/inflow-channel, cases/weir) ---
sphworks_test(test_validation_open_boundaries SOURCES test_open_boundaries.cpp
  LIBS sphworks::io LABELS validation TIMEOUT 1200)
add_dependencies(test_validation_open_boundaries sph-mesh2particles sph-wall sph-solve sph-post)
# The broad-crested weir's discharge coefficient (cases/weir variant broad, > 30 min): `long`.
sphworks_test(test_validation_open_boundaries_long SOURCES test_open_boundaries.cpp
  LIBS sphworks::io LABELS long TIMEOUT 3600)
target_compile_definitions(test_validation_open_boundaries_long PRIVATE
                           SPHWORKS_OPEN_BOUNDARIES_LONG)
add_dependencies(test_validation_open_boundaries_long sph-mesh2particles sph-wall sph-solve)
# The ski-jump spillway's jets against the ballistic range, three lip angles (cases/spillway
# variant flood through sph-run, about 2.5 hours on 2 cores): `long`.
sphworks_test(test_validation_spillway_long SOURCES test_spillway.cpp
  LIBS sphworks::io sphworks::geometry LABELS long TIMEOUT 36000)
add_dependencies(test_validation_spillway_long sph-run sph-mesh2particles sph-wall sph-solve sph-post)
