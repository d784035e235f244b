#!/usr/bin/env bash
# poincare's quick start on Debian 12: installs what is missing, configures, builds, and
# then either runs the main job or the whole test suite.
#
#   scripts/quickstart.sh run     # the coupled hoppers' limit cycle and its multipliers
#   scripts/quickstart.sh test    # every test (CTest)
#
# Root, or a user with sudo. Environment: BUILD_DIR (default build), JOBS (default nproc),
# BUILD_TYPE (default Release), POINCARE_SANITIZE=ON for an ASan+UBSan build.
set -euo pipefail

mode="${1:-run}"
case "$mode" in
  run|test|build) ;;
  *) echo "usage: $0 run|test|build" >&2; exit 2 ;;
esac

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build_dir="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

packages=(build-essential cmake ninja-build pkg-config
          libeigen3-dev libsimbody-dev liburdfdom-dev libceres-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox graphviz)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "quickstart: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  echo "quickstart: installing ${missing[*]}"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
      -DPOINCARE_SANITIZE="${POINCARE_SANITIZE:-OFF}" >/dev/null
cmake --build "$build_dir" -j "$jobs"

case "$mode" in
  run)
    "$build_dir/cli/poincare" limit-cycle coupled-hoppers
    ;;
  test)
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
    ;;
  build) ;;
esac
