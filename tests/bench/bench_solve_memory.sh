#!/usr/bin/env bash
# The solver's memory per particle (WCSPH issue, bench item 3; docs/performance.md "Memory"):
# SPHERIC test 2 with a preset at two spacings, 20 steps each, one snapshot. sph-solve reports
# its peak resident memory above what the process held when the run began; that peak also holds
# what does not grow with the particle count (the libraries' code pages touched after the start,
# HDF5's chunk and filter buffers, thread stacks: ~5-10 MB). The marginal cost, the slope
# between the two runs, is what a particle costs.
# Usage: bench_solve_memory.sh BUILD_DIR SOURCE_DIR [dualsphysics|seed|recommended]
set -euo pipefail
build="$1"; src="$2"; preset="${3:-dualsphysics}"
case_file="$src/cases/spheric-test2/case.toml"
case "$preset" in
  dualsphysics) spacings=(0.02 0.014); layers=(--set geometry.tank.layers=0 --set geometry.box.layers=0) ;;
  seed|recommended) spacings=(0.0275 0.018333333333333333); layers=() ;;
  *) echo "bench_solve_memory.sh: unknown preset '$preset' (dualsphysics, seed or recommended)" >&2
     exit 2 ;;
esac
results=()
for dr in "${spacings[@]}"; do
  dir="$build/bench-memory-$preset-$dr"
  rm -rf "$dir"
  sets=(--set lattice.dr="$dr" "${layers[@]}")
  "$build/apps/sph-mesh2particles/sph-mesh2particles" -q "$case_file" "${sets[@]}" --out-dir "$dir"
  "$build/apps/sph-wall/sph-wall" -q "$case_file" "${sets[@]}" --run-dir "$dir"
  "$build/apps/sph-solve/sph-solve" "$case_file" "${sets[@]}" --set solver.preset="$preset" \
    --set output.interval=10 --until-step 20 --run-dir "$dir" > "$dir/solve.log" 2>&1
  results+=("$dir/solve.log")
done
python3 - "${results[@]}" <<'PY'
import re, sys
runs = []
for f in sys.argv[1:]:
    text = open(f).read()
    n = int(re.search(r"(\d+) particles \(", text).group(1))
    mib = float(re.search(r"peak memory of the run ([0-9.e+]+) MiB", text).group(1))
    runs.append((n, mib * 1048576))
    print(f"bench: {n} particles, peak {mib:.1f} MiB = {mib * 1048576 / n:.0f} bytes per particle")
(n1, b1), (n2, b2) = runs
print(f"bench: marginal {(b2 - b1) / (n2 - n1):.0f} bytes per particle "
      f"(slope between {n1} and {n2} particles)")
PY
