# Benchmarks (label bench): run with ctest -L bench, see docs/performance.md.

# Inside classification of lattice nodes (sphworks::geometry, CGAL): nodes/s, 1 and 2 threads.
add_executable(bench_classify bench_classify.cpp)
target_link_libraries(bench_classify PRIVATE sphworks::geometry sphworks::options)
add_test(NAME bench_classify COMMAND bench_classify)
set_tests_properties(bench_classify PROPERTIES LABELS bench TIMEOUT 1800)
