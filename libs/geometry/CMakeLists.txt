# sphworks::geometry — mesh import (assimp; gmsh for CAD), DEM import (GDAL), primitives and
# transforms, CGAL repair, inside tests, lattice sampling. CGAL headers are slow to compile:
# they stay in few translation units.
add_library(sphworks_geometry)
add_library(sphworks::geometry ALIAS sphworks_geometry)
target_include_directories(sphworks_geometry PUBLIC include)
target_link_libraries(sphworks_geometry
  PUBLIC sphworks::core sphworks::io
  PRIVATE sphworks::options assimp::assimp sphworks_gmsh GDAL::GDAL CGAL::CGAL OpenMP::OpenMP_CXX)

target_sources(sphworks_geometry PRIVATE src/lattice.cpp)

# --- import: meshes, CAD, DEMs, primitives, transforms ---
target_sources(sphworks_geometry PRIVATE
  src/mesh_import.cpp src/mesh_import_assimp.cpp src/cad_import_gmsh.cpp src/spillway_gmsh.cpp src/spillway_case.cpp
  src/dem_import_gdal.cpp src/primitives.cpp src/transform.cpp)

# --- CGAL: repair, inside tests, distances, lattice fill ---
target_sources(sphworks_geometry PRIVATE src/mesh_repair.cpp src/solid.cpp src/fill.cpp)

# --- the sph-mesh2particles stage (case -> fluid set + surface set) ---
target_sources(sphworks_geometry PRIVATE src/mesh2particles.cpp)

# --- the sph-wall stage (surfaces -> walls.h5) ---
target_sources(sphworks_geometry PRIVATE src/wall_stage.cpp)

# --- walls: surface sampling, fictitious layers, edge fill ---
target_sources(sphworks_geometry PRIVATE
  src/wall_sampling.cpp src/wall_patches.cpp src/wall_curved.cpp src/wall_query.cpp
  src/wall_gap.cpp src/wall_lattice.cpp)

# --- 2-D convex hull (footprints in sph-post) ---
target_sources(sphworks_geometry PRIVATE src/convex_hull.cpp)
