#!/usr/bin/env bash
# sph-solve across MPI ranks (issue 5, bench items; docs/performance.md "Across MPI ranks",
# docs/scaling.md). SPHERIC test 2 at the paper's spacing (dr = 0.55/30, 1 wall + 3 fictitious
# layers, ~260,000 particles), the recommended WCSPH preset, STEPS steps from t = 0, as:
#   1 rank x 1 thread, 2 ranks x 1 thread (strong scaling 1 -> 2), 1 rank x 2 threads (the
#   hybrid comparison), then 3 and 4 ranks x 1 thread (oversubscribed on 2 cores: only their
#   bytes and message counts mean something, not their times).
# Usage: bench_mpi_scaling.sh BUILD_DIR SOURCE_DIR [STEPS]   (default 60 steps)
# Prints, per run, particle-steps/s and the halo line (bytes sent, time in MPI calls per step and
# rank), then the efficiency of 2 ranks against 1.
set -euo pipefail
build="$1"; src="$2"; steps="${3:-60}"
case_file="$src/cases/spheric-test2/case.toml"
dir="$build/bench-mpi-scaling"
rm -rf "$dir"
mkdir -p "$dir/inputs"
"$build/apps/sph-mesh2particles/sph-mesh2particles" -q "$case_file" --variant paper --out-dir "$dir/inputs"
"$build/apps/sph-wall/sph-wall" -q "$case_file" --variant paper --run-dir "$dir/inputs"
mpiexec_cmd=(mpiexec --oversubscribe --bind-to none)
[ "$(id -u)" = 0 ] && mpiexec_cmd+=(--allow-run-as-root)

declare -A rate
run() {  # ranks threads
  local n="$1" t="$2" name="r$1t$2"
  mkdir -p "$dir/$name"
  cp "$dir/inputs"/{fluid.h5,walls.h5,surfaces.h5} "$dir/$name/"
  OMP_NUM_THREADS="$t" "${mpiexec_cmd[@]}" -n "$n" "$build/apps/sph-solve/sph-solve" \
    "$case_file" --variant paper --set output.interval=10 --set output.progress_interval=60 \
    --set "solver.threads=$t" --until-step "$steps" --run-dir "$dir/$name" > "$dir/$name.log" 2>&1
  local r
  r=$(grep -o '[0-9.e+]* particle-steps/s;' "$dir/$name.log" | tail -1 | cut -d' ' -f1)
  rate[$name]="$r"
  echo "bench: $n rank(s) x $t thread(s): $r particle-steps/s ($(grep -o '[0-9]* steps in [^,]*' "$dir/$name.log" | tail -1))"
  grep -h 'halo per step' "$dir/$name.log" | sed 's/^.*halo per step/bench:   halo per step/' || true
}
run 1 1
run 2 1
run 1 2
run 3 1
run 4 1
python3 - "${rate[r1t1]}" "${rate[r2t1]}" "${rate[r1t2]}" <<'PY'
import sys
one, two_ranks, two_threads = (float(x) for x in sys.argv[1:4])
print(f"bench: strong scaling 1 -> 2 ranks: speed-up {two_ranks / one:.2f}, "
      f"efficiency {100 * two_ranks / (2 * one):.0f}% (target >= 85%)")
print(f"bench: 2 ranks x 1 thread / 1 rank x 2 threads: {two_ranks / two_threads:.2f}")
PY
