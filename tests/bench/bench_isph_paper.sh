#!/usr/bin/env bash
# ISPH at the paper's resolution (issue 6, `bench`; docs/performance.md "ISPH at the paper's
# spacing"). SPHERIC test 2's `paper-isph` variant: dr = 0.55/30, periodic across the tank as
# the paper's ISPH run (108,540 fluid particles; 1 wall + 3 fictitious layers: 173,722
# particles in all, the paper's 173,720), the recommended ISPH preset, STEPS steps from t = 0 as
#   1 rank x 2 threads and 2 ranks x 1 thread (the pressure equation distributed over the ranks).
# VARIANT `paper` runs the whole tank instead (y walls: 260,208 particles).
# Usage: bench_isph_paper.sh BUILD_DIR SOURCE_DIR [STEPS [VARIANT]]   (default 10, paper-isph)
# Prints, per run: seconds per step, the pressure solve's share (setup: matrix, vectors and
# BoomerAMG; solve: BiCGSTAB) from out/ppe.csv, particle-steps/s, peak memory, and the time that
# the paper's 6 s of flow would take at that rate with the run's mean time step.
set -euo pipefail
build="$1"; src="$2"; steps="${3:-10}"; variant="${4:-paper-isph}"
case_file="$src/cases/spheric-test2/case.toml"
dir="$build/bench-isph-paper"
rm -rf "$dir"
mkdir -p "$dir/inputs"
"$build/apps/sph-mesh2particles/sph-mesh2particles" -q "$case_file" --variant "$variant" --out-dir "$dir/inputs"
"$build/apps/sph-wall/sph-wall" -q "$case_file" --variant "$variant" --run-dir "$dir/inputs"
mpiexec_cmd=(mpiexec --oversubscribe --bind-to none)
[ "$(id -u)" = 0 ] && mpiexec_cmd+=(--allow-run-as-root)

run() {  # ranks threads
  local n="$1" t="$2" name="r$1t$2"
  mkdir -p "$dir/$name"
  cp "$dir/inputs"/{fluid.h5,walls.h5,surfaces.h5} "$dir/$name/"
  local start end
  start=$(date +%s.%N)
  OMP_NUM_THREADS="$t" "${mpiexec_cmd[@]}" -n "$n" "$build/apps/sph-solve/sph-solve" \
    "$case_file" --variant "$variant" --set solver.scheme=isph --set output.interval=10 \
    --set output.progress_interval=60 --set "solver.threads=$t" --until-step "$steps" \
    --run-dir "$dir/$name" > "$dir/$name.log" 2>&1
  end=$(date +%s.%N)
  python3 - "$dir/$name" "$n" "$t" "$start" "$end" <<'PY'
import csv, re, sys
run, ranks, threads, start, end = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
log = open(run + ".log").read()
rows = list(csv.DictReader(open(run + "/out/ppe.csv")))
steps = len(rows)
dt = sum(float(r["dt [s]"]) for r in rows) / steps
setup = sum(float(r["setup [s]"]) for r in rows) / steps
solve = sum(float(r["solve [s]"]) for r in rows) / steps
its = [int(r["iterations"]) for r in rows]
rate = float(re.findall(r"([0-9.e+]+) particle-steps/s;", log)[-1])
done = re.findall(r"(\d+) steps in ([^,]+),", log)[-1]
mem = re.findall(r"peak memory of the run ([0-9.]+) MiB = ([0-9.]+) bytes per particle", log)
particles = int(re.findall(r"(\d+) fluid, (\d+) wall and fictitious", log)[-1][0]) + \
            int(re.findall(r"(\d+) fluid, (\d+) wall and fictitious", log)[-1][1])
per_step = particles / rate
print(f"bench: ISPH {ranks} rank(s) x {threads} thread(s): {particles} particles, {done[0]} steps in "
      f"{done[1]}, {per_step:.2f} s a step, {rate:.4g} particle-steps/s; PPE per step (rank 0) setup "
      f"{setup:.2f} s + solve {solve:.2f} s = {100 * (setup + solve) / per_step:.0f}% of the step, "
      f"BiCGSTAB {min(its)}-{max(its)} iterations; mean dt {dt * 1e3:.2f} ms")
if mem:
    print(f"bench:   peak memory (rank 0) {float(mem[-1][0]):.0f} MiB = {float(mem[-1][1]):.0f} bytes per particle")
print(f"bench:   the paper's 6 s of flow at this rate: {6 / dt:.0f} steps, {6 / dt * per_step / 3600:.2f} h "
      f"(required: under 1 h on the 2 cores here, goal 0.5 h; the paper: 48.5 h on one processor)")
PY
}
run 1 2
run 2 1
