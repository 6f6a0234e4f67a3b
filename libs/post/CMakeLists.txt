# sphworks::post — what sph-post computes from particle files: for now the wall-crossing check
# (independent of the solver) and the fluid count check. Geometry queries go through
# sphworks::geometry (no CGAL here).
add_library(sphworks_post)
add_library(sphworks::post ALIAS sphworks_post)
target_include_directories(sphworks_post PUBLIC include)
target_link_libraries(sphworks_post
  PUBLIC sphworks::geometry sphworks::io sphworks::core
  PRIVATE sphworks::options OpenMP::OpenMP_CXX)

# --- wall crossings, fluid count ---
target_sources(sphworks_post PRIVATE src/wall_crossing.cpp)

# --- the run folder: snapshots and their selection ---
target_sources(sphworks_post PRIVATE src/run_folder.cpp)
