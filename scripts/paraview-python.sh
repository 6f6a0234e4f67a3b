#!/usr/bin/env bash
# Runs a Python script in ParaView's own Python, pvpython (offscreen), or pvbatch with --pvbatch,
# with ParaView's modules (paraview.simple) importable:
#     bash scripts/paraview-python.sh [--pvbatch] SCRIPT.py [ARGS...]
# Debian 12 cannot install python3-paraview (which holds them) beside python3-vtk9, a dependency
# of libvtk9-dev that the build needs. The `paraview` package (pvbatch, the libraries) installs
# beside it, so this script installs that if it is missing and unpacks the python3-paraview
# package of the same version into a folder of its own (apt-get download + dpkg-deb -x; not
# registered with dpkg, nothing of the system's is replaced), put first on PYTHONPATH; pvpython
# comes from that package too.
# Folder: $SPHWORKS_PARAVIEW_PY, default ~/.cache/sphworks/python3-paraview-VERSION.
# Used by the `paraview`-label tests (tests/paraview) and scripts/make-screenshots.sh, both with
# --pvbatch: the unpacked pvpython crashed (SIGSEGV) at start-up on some runs here, pvbatch never.
set -euo pipefail
batch=0
if [[ ${1:-} == --pvbatch ]]; then batch=1; shift; fi
[[ $# -ge 1 ]] || { echo "usage: paraview-python.sh [--pvbatch] SCRIPT.py [ARGS...]" >&2; exit 2; }
sudo_cmd=""; [[ $(id -u) -eq 0 ]] || sudo_cmd=sudo
if ! dpkg-query -W -f='${Status}' paraview 2>/dev/null | grep -q "ok installed"; then
  echo "paraview-python.sh: installing Debian's paraview (pvbatch; it installs beside libvtk9-dev)" >&2
  $sudo_cmd apt-get install -y --no-install-recommends paraview >&2
fi
if dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "ok installed"; then
  if [[ $batch -eq 1 ]]; then exec pvbatch "$@"; fi
  exec pvpython --force-offscreen-rendering "$@"
fi
version=$(dpkg-query -W -f='${Version}' paraview)
dir=${SPHWORKS_PARAVIEW_PY:-$HOME/.cache/sphworks/python3-paraview-$version}
modules="$dir/usr/lib/python3/dist-packages"
if [[ ! -d "$modules/paraview" ]]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  echo "paraview-python.sh: unpacking python3-paraview $version into $dir (not installed with dpkg)" >&2
  (cd "$tmp" && apt-get download "python3-paraview=$version" >&2) ||
    { echo "paraview-python.sh: could not download python3-paraview $version from the Debian archive" >&2; exit 2; }
  mkdir -p "$dir.partial"
  dpkg-deb -x "$tmp"/python3-paraview_*.deb "$dir.partial"
  rm -rf "$dir" && mv "$dir.partial" "$dir"
fi
export PYTHONPATH="$modules${PYTHONPATH:+:$PYTHONPATH}"
if [[ $batch -eq 1 ]]; then exec pvbatch "$@"; fi
exec "$dir/usr/bin/pvpython" --force-offscreen-rendering "$@"
