# Test suite. Labels: unit, apps, validation (default suite), long, bench, paraview (run by
# documented commands, see docs/validation.md and docs/performance.md).
include(GoogleTest)

# sphworks_test(NAME SOURCES src... LIBS lib... [LABELS l...] [TIMEOUT s])
# One GoogleTest executable registered as one CTest test per test case.
function(sphworks_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} sphworks_test_support GTest::gtest_main
                        sphworks::options)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_library(sphworks_test_support INTERFACE)
target_include_directories(sphworks_test_support INTERFACE support)
target_compile_definitions(sphworks_test_support INTERFACE
  SPHWORKS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPHWORKS_BINARY_DIR="${PROJECT_BINARY_DIR}")

add_subdirectory(unit)
add_subdirectory(apps)
add_subdirectory(validation)
add_subdirectory(paraview)
if(SPHWORKS_BENCH)
  add_subdirectory(bench)
endif()
