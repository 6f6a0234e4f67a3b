#!/usr/bin/env bash
# sphworks setup: installs the Debian 12 packages sphworks needs (skipping those already there),
# configures and builds in Release, then optionally runs the test suite or the default case.
#
#   bash scripts/setup.sh            install + build
#   bash scripts/setup.sh --run      install + build + sph-run on cases/spheric-test2
#   bash scripts/setup.sh --test     install + build + run the default test suite
#
# Options: --build-dir DIR (default: build), --jobs N (default: all cores), --no-install.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
jobs="$(nproc)"
do_install=1
action=build

while [ $# -gt 0 ]; do
  case "$1" in
    --run) action=run ;;
    --test) action=test ;;
    --build-dir) build_dir="$(realpath -m "$2")"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --no-install) do_install=0 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

# Build tools and libraries, each for its job (design §3). --no-install-recommends keeps the
# download small: VTK's recommends alone pull in hundreds of megabytes.
packages=(
  g++ cmake ninja-build pkg-config git
  libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
  libeigen3-dev libtomlplusplus-dev libcli11-dev libgtest-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libassimp-dev libgmsh-dev libgdal-dev libvtk9-dev libhypre-dev
  nlohmann-json3-dev libssl-dev
  gnuplot-nox
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    local status
    status="$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
    [ "$status" = "install ok installed" ] || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} Debian packages already installed"
    return
  fi
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

[ "$do_install" -eq 1 ] && install_packages

echo "setup: configuring $build_dir (Release)"
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >"$root/.setup-configure.log" 2>&1 \
  || { cat "$root/.setup-configure.log"; echo "setup: configure failed" >&2; exit 1; }
grep -A14 'sphworks .* configuration' "$root/.setup-configure.log" || true
rm -f "$root/.setup-configure.log"
echo "setup: building with $jobs jobs"
cmake --build "$build_dir" -j "$jobs"

case "$action" in
  test)
    # The default suite: everything but the long runs, benchmarks and ParaView checks, which
    # are run by the commands in docs/validation.md and docs/performance.md.
    log="$build_dir/ctest-default.log"
    set +e
    (cd "$build_dir" && ctest -LE 'long|bench|paraview|open' --output-on-failure -j "$jobs" \
       --timeout 600) 2>&1 | tee "$log"
    rc=${PIPESTATUS[0]}
    set -e
    echo
    echo "Ten slowest tests:"
    grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+:' "$log" \
      | sed -E 's/.*Test +#[0-9]+: ([^ ]+) .* ([0-9.]+) sec.*/\2 \1/' | sort -rn \
      | awk 'NR <= 10 {printf "  %8.2f s  %s\n", $1, $2}' || true
    echo
    grep -E 'tests passed|tests failed out of' "$log" | tail -1 || true
    exit "$rc"
    ;;
  run)
    # The main job: sph-run on the shipped default case (docs/sph-run.md): particles, walls,
    # the solver, and the post-processing (the wall-crossing check of every snapshot, the
    # probes and forces against the MARIN data, pressure maps). A second run skips the stages
    # whose inputs did not change and resumes an interrupted solve.
    out="$root/runs/spheric-test2/default"
    (cd "$root" && "$build_dir/apps/sph-run/sph-run" cases/spheric-test2/case.toml)
    echo "setup: done. In ParaView open $out/out/particles.xmf (the flow, XDMF Reader),"
    echo "       $out/walls.vtu and $out/surfaces.vtp; probes and forces: $out/out/*.csv,"
    echo "       plotted against the MARIN data in $out/post/plots/*.png; what ran:"
    echo "       $out/manifest.json."
    ;;
esac
