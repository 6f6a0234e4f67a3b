#!/usr/bin/env bash
# The `paraview` test: a short still-tank run through the stages (sph-mesh2particles, sph-wall,
# sph-solve to 0.03 s with snapshots every 0.01 s, sph-post surface), then ParaView's own readers
# open every output — the stage .vtu/.vtp files, the solver's particles.xmf as a time series,
# sph-post's surface.pvd — and check their values (check_outputs.py, in pvbatch through
# scripts/paraview-python.sh, which fetches ParaView's Python modules on first use).
#     bash tests/paraview/test_outputs.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
case_file="$src/cases/hydrostatic-tank/case.toml"
run="$build/test-scratch/paraview-outputs"
rm -rf "$run"
"$build/apps/sph-mesh2particles/sph-mesh2particles" -q "$case_file" --out-dir "$run"
"$build/apps/sph-wall/sph-wall" -q "$case_file" --run-dir "$run"
"$build/apps/sph-solve/sph-solve" -q "$case_file" --run-dir "$run" --set solver.t_end=0.03 \
  --set output.interval=0.01
"$build/apps/sph-post/sph-post" surface -q "$run" --case "$case_file"
# rho0, g, the still water's level and dr of the case.
bash "$src/scripts/paraview-python.sh" --pvbatch "$src/tests/paraview/check_outputs.py" "$run" 1000 9.81 0.5 0.025
