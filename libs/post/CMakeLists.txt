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
target_sources(sphworks_post PRIVATE src/wall_crossing.cpp src/fluid_balance.cpp)

# --- the run folder: snapshots and their selection ---
target_sources(sphworks_post PRIVATE src/run_folder.cpp)

# --- pressure maps, discharge, jet (VTK only in the *_vtk.cpp files) ---
target_link_libraries(sphworks_post PUBLIC sphworks::sph PRIVATE sphworks::solver ${VTK_LIBRARIES})
target_sources(sphworks_post PRIVATE src/pressure_map.cpp src/pressure_map_common.cpp
  src/pressure_map_vtk.cpp src/discharge.cpp src/jet.cpp src/jet_vtk.cpp src/run_summary.cpp)

# --- free surface (VTK only in src/free_surface_vtk.cpp; FiltersCore for vtkFlyingEdges3D) ---
target_sources(sphworks_post PRIVATE src/free_surface.cpp src/free_surface_field.cpp
  src/free_surface_vtk.cpp src/free_surface_series.cpp src/free_surface_periodic.cpp)
target_link_libraries(sphworks_post PUBLIC sphworks::spatial PRIVATE VTK::FiltersCore)
# sqrt without errno, so the fluid-fraction sums vectorise (r^2 >= 0: no result changes).
set_source_files_properties(src/free_surface.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# --- plots of probes and forces (gnuplot at run time, no VTK) ---
target_sources(sphworks_post PRIVATE src/plot_series.cpp src/plot_script.cpp src/plot_render.cpp)
