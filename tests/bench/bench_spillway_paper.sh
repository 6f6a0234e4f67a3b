#!/usr/bin/env bash
# The spillway's `paper` variant (dr = 0.2 m, issue 9; docs/performance.md "Spillway at the
# paper's spacing"): set up by sph-run, then a short solve of T seconds of flow (default 0.05 s)
# on NP ranks, and the projection of its rate to the paper's 16 s of flow: here, and on 1,024
# cores at this machine's per-core rate (the paper: about 5 days on 1,024 BlueGene/L cores).
# Usage: bench_spillway_paper.sh BUILD_DIR SOURCE_DIR [NP] [T]
set -euo pipefail
build="$1"; src="$2"; np="${3:-1}"; t="${4:-0.05}"
dir="$build/bench-spillway-paper"
rm -rf "$dir"
"$build/apps/sph-run/sph-run" "$src/cases/spillway/case.toml" --variant paper --np "$np" \
  --run-dir "$dir" --set solver.t_end="$t" --set output.interval="$t" \
  --set output.progress_interval=30 -q || true  # the post stage of so short a run may find no jet
log="$dir/logs/solve.log"
python3 - "$log" "$np" "$t" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
np, t = int(sys.argv[2]), float(sys.argv[3])
n = re.search(r"(\d+) particles \((\d+) fluid", text)
d = re.search(r"done: step (\d+), t = ([0-9.e+-]+) s; (\d+) steps in .*?, ([0-9.e+]+) particle-steps/s", text)
if not (n and d):
    sys.exit("bench: no solver summary in " + sys.argv[1])
total, fluid = int(n.group(1)), int(n.group(2))
steps, rate, sim = int(d.group(3)), float(d.group(4)), float(d.group(2))
steps_16 = steps / sim * 16.0  # the same step size over 16 s (the jet adds particles: a floor)
wall_here = steps_16 * total / rate
per_core = rate / 2  # this machine's 2 cores were busy (2 threads, or 2 ranks)
wall_1024 = steps_16 * total / (per_core * 1024)
print(f"bench: {total} particles ({fluid} fluid) at t = 0, {steps} steps for {sim:.3g} s, "
      f"{rate:.3g} particle-steps/s on {np} rank(s)")
print(f"bench: 16 s of flow = {steps_16:.0f} steps: {wall_here / 3600:.1f} h here, "
      f"{wall_1024 / 60:.1f} min on 1,024 cores at this machine's per-core rate, if it "
      f"scaled perfectly (the paper: about 5 days on 1,024 BlueGene/L cores)")
PY
