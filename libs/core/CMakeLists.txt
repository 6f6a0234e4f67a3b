# sphworks::core — particle storage, particle kinds, errors, logging, progress. No dependency
# but Eigen (small fixed-size vectors).
find_package(Git QUIET)
set(SPHWORKS_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE SPHWORKS_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(NOT SPHWORKS_GIT_REVISION)
    set(SPHWORKS_GIT_REVISION "unknown")
  endif()
endif()
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)

add_library(sphworks_core
  src/particle_set.cpp
  src/log.cpp
  src/progress.cpp
  src/error.cpp
  src/triangle_mesh.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(sphworks::core ALIAS sphworks_core)
target_include_directories(sphworks_core PUBLIC include)
target_link_libraries(sphworks_core PUBLIC Eigen3::Eigen PRIVATE sphworks::options)
