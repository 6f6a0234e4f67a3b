# Benchmarks (label bench): run with ctest -L bench, see docs/performance.md.
