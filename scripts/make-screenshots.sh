#!/usr/bin/env bash
# Renders the user guide's ParaView pictures (docs/images/spillway_*.png) from a finished
# sph-run folder with ParaView's own pvbatch under a virtual X server:
#     bash scripts/make-screenshots.sh RUN_DIR [OUT_DIR] [TIME]
# e.g. after `sph-run cases/spillway/case.toml --variant coarse`:
#     bash scripts/make-screenshots.sh runs/spillway/coarse docs/images 6
# ParaView's Python comes through scripts/paraview-python.sh (Debian 12 cannot install python3-paraview
# beside python3-vtk9, which libvtk9-dev needs: paraview-python.sh unpacks it into a folder of its own);
# xvfb gives pvbatch a display to render on. --swap-packages is accepted and no longer needed.
set -euo pipefail
if [[ ${1:-} == --swap-packages ]]; then shift; fi
run_dir=${1:?usage: make-screenshots.sh RUN_DIR [OUT_DIR] [TIME]}
out_dir=${2:-docs/images}
here=$(cd "$(dirname "$0")" && pwd)
for f in surfaces.vtp walls.vtu fluid.vtu out/particles.xmf post/pressure_spillway.pvd; do
  [[ -e "$run_dir/$f" ]] || { echo "make-screenshots.sh: $run_dir/$f is missing: run sph-run on the case first" >&2; exit 2; }
done
sudo_cmd=""; [[ $(id -u) -eq 0 ]] || sudo_cmd=sudo
if ! command -v xvfb-run >/dev/null; then
  $sudo_cmd apt-get install -y --no-install-recommends xvfb xauth
fi
# pvbatch runs ParaView's Python (the system one, not a virtual environment's).
PATH=/usr/bin:$PATH xvfb-run -a -s "-screen 0 1600x1000x24" \
  bash "$here/paraview-python.sh" --pvbatch "$here/screenshots.py" "$run_dir" "$out_dir" ${3:+"$3"}
