#!/usr/bin/env bash
# The `long` SPHERIC test 2 runs of the WCSPH issue (docs/validation.md "SPHERIC test 2, paper
# spacing"): the case's `paper` variant (dr = 0.55/30, 260,208 particles) to t = 6 s with one
# preset, through sph-run, then the numbers against the MARIN data (scripts/spheric-metrics.py)
# and sph-post's plots (RUN_DIR/post/plots/*.png).
#
# Usage: scripts/spheric-paper-run.sh PRESET [BUILD_DIR] [RUN_ROOT]
#   PRESET     recommended | seed | dualsphysics (solver.preset)
#   BUILD_DIR  the Release build (default: build)
#   RUN_ROOT   where the run folder PRESET/ goes (default: runs/spheric-paper)
#
# Hours of work on 2 cores (docs/validation.md has the figures). Interrupting it (Ctrl-C, kill,
# a power cut) loses at most checkpoint_every steps: the same command resumes the solve from
# its last checkpoint (sph-run), then runs the post stage and the metrics.
set -euo pipefail
preset="${1:?usage: spheric-paper-run.sh PRESET [BUILD_DIR] [RUN_ROOT]}"
build="${2:-build}"
root="${3:-runs/spheric-paper}"
src="$(cd "$(dirname "$0")/.." && pwd)"
case "$preset" in
  recommended|seed|dualsphysics) ;;
  *) echo "spheric-paper-run.sh: unknown preset '$preset' (recommended, seed or dualsphysics)" >&2
     exit 2 ;;
esac
[ -x "$build/apps/sph-run/sph-run" ] || {
  echo "spheric-paper-run.sh: no $build/apps/sph-run/sph-run; build first (README) or give BUILD_DIR" >&2
  exit 2; }
dir="$root/$preset"
mkdir -p "$dir"
# A checkpoint every 500 steps (a few minutes at this size); snapshots every 0.05 s (121 files,
# ~3 GB) for sph-post.
"$build/apps/sph-run/sph-run" "$src/cases/spheric-test2/case.toml" --variant paper \
  --set solver.preset="$preset" --set solver.t_end=6 --set output.checkpoint_every=500 \
  --run-dir "$dir"
python3 "$src/scripts/spheric-metrics.py" "$dir" \
  "$src/cases/spheric-test2/reference/test_case_2_exp_data.dat" | tee "$dir/marin-metrics.txt"
