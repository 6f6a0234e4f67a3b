# sphworks::spatial — cell list (canonical (cell, id) order), neighbour and pair iteration with
# periodic images (docs/neighbours.md). Depends on sphworks::core and OpenMP only; the pair loops
# are templates in the headers, so OpenMP's flags travel with the target (PUBLIC).
add_library(sphworks_spatial src/cell_grid.cpp src/active_cells.cpp)
add_library(sphworks::spatial ALIAS sphworks_spatial)
target_include_directories(sphworks_spatial PUBLIC include)
target_link_libraries(sphworks_spatial PUBLIC sphworks::core OpenMP::OpenMP_CXX
                      PRIVATE sphworks::options)
