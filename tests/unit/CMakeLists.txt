# Unit tests per module.
sphworks_test(test_core SOURCES core/test_particle_set.cpp core/test_error.cpp
              LIBS sphworks::core)

# --- io: particle and surface files, VTK writers ---

# --- io: case files ---

# --- geometry: import ---

# --- geometry: CGAL, lattice fill ---
