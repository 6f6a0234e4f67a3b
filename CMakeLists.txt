cmake_minimum_required(VERSION 3.22)
project(sphworks VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "3-D free-surface SPH toolchain for hydraulic structures")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHWORKS_NATIVE "Optimise for this CPU (-march=native) in Release builds" ON)
option(SPHWORKS_WERROR "Treat compiler warnings as errors" OFF)
option(SPHWORKS_TESTS "Build the test suite" ON)
option(SPHWORKS_BENCH "Build the benchmarks under tests/bench" ON)

include(cmake/SphworksWarnings.cmake)
include(cmake/SphworksDependencies.cmake)

enable_testing()

add_subdirectory(libs/core)
add_subdirectory(libs/io)
add_subdirectory(libs/geometry)
add_subdirectory(libs/spatial)
add_subdirectory(libs/parallel)
add_subdirectory(libs/sph)
add_subdirectory(libs/post)
add_subdirectory(libs/solver)
add_subdirectory(libs/pipeline)
add_subdirectory(apps/common)
add_subdirectory(apps/sph-mesh2particles)
add_subdirectory(apps/sph-wall)
add_subdirectory(apps/sph-solve)
add_subdirectory(apps/sph-post)
add_subdirectory(apps/sph-run)
add_subdirectory(tools)

if(SPHWORKS_TESTS)
  add_subdirectory(tests)
endif()

include(cmake/SphworksSummary.cmake)
