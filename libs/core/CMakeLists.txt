# sphworks::core — particle storage, particle kinds, errors, logging, progress. No dependency
# but Eigen (small fixed-size vectors).
find_package(Git QUIET)
# The revision (git describe) is written at build time, by every build: see the script.
set(SPHWORKS_REVISION_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/revision.cpp.in -DOUT=${CMAKE_CURRENT_BINARY_DIR}/revision.cpp
    -P ${PROJECT_SOURCE_DIR}/cmake/SphworksRevision.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${SPHWORKS_REVISION_ARGS})
add_custom_target(sphworks_revision
  COMMAND ${CMAKE_COMMAND} ${SPHWORKS_REVISION_ARGS}
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp
  COMMENT "sphworks revision (git describe)" VERBATIM)
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)

add_library(sphworks_core
  src/particle_set.cpp
  src/log.cpp
  src/progress.cpp
  src/error.cpp
  src/triangle_mesh.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
add_library(sphworks::core ALIAS sphworks_core)
add_dependencies(sphworks_core sphworks_revision)
target_include_directories(sphworks_core PUBLIC include)
target_link_libraries(sphworks_core PUBLIC Eigen3::Eigen PRIVATE sphworks::options)
