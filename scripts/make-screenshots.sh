#!/usr/bin/env bash
# Renders the user guide's ParaView pictures (docs/images/spillway_*.png) from a finished
# sph-run folder with ParaView's own pvbatch under a virtual X server:
#     bash scripts/make-screenshots.sh [--swap-packages] RUN_DIR [OUT_DIR] [TIME]
# e.g. after `sph-run cases/spillway/case.toml --variant coarse`:
#     bash scripts/make-screenshots.sh --swap-packages runs/spillway/coarse docs/images 6
# pvbatch needs python3-paraview, which Debian 12 cannot install beside python3-vtk9 (a
# dependency of libvtk9-dev, which the build needs). --swap-packages installs paraview,
# python3-paraview and xvfb (removing libvtk9-dev), renders, then reinstalls libvtk9-dev and
# python3-vtk9; without it the script renders only where python3-paraview is already there.
set -euo pipefail
swap=0
if [[ ${1:-} == --swap-packages ]]; then swap=1; shift; fi
run_dir=${1:?usage: make-screenshots.sh [--swap-packages] RUN_DIR [OUT_DIR] [TIME]}
out_dir=${2:-docs/images}
here=$(cd "$(dirname "$0")" && pwd)
for f in surfaces.vtp walls.vtu fluid.vtu out/particles.xmf post/pressure_spillway.pvd; do
  [[ -e "$run_dir/$f" ]] || { echo "make-screenshots.sh: $run_dir/$f is missing: run sph-run on the case first" >&2; exit 2; }
done
sudo_cmd=""; [[ $(id -u) -eq 0 ]] || sudo_cmd=sudo
if ! dpkg -s python3-paraview >/dev/null 2>&1; then
  if [[ $swap -eq 0 ]]; then
    echo "make-screenshots.sh: python3-paraview is not installed; rerun with --swap-packages to install it for the rendering (libvtk9-dev is removed meanwhile and reinstalled after)" >&2
    exit 2
  fi
  trap '$sudo_cmd apt-get install -y libvtk9-dev python3-vtk9 >/dev/null' EXIT
  $sudo_cmd apt-get install -y --no-install-recommends paraview python3-paraview xvfb xauth
fi
# pvbatch runs ParaView's Python (the system one, not a virtual environment's).
PATH=/usr/bin:$PATH xvfb-run -a -s "-screen 0 1600x1000x24" \
  pvbatch "$here/screenshots.py" "$run_dir" "$out_dir" ${3:+"$3"}
