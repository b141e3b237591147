#!/usr/bin/env bash
# The two set-up commands of the README, from a clean clone on Debian 12:
#   tools/dev.sh render [raio render options]   install what is missing, build, render paper:f9
#   tools/dev.sh test                           install what is missing, build, run every test
# BUILD_DIR (default build) and JOBS (default: all cores) may be set. CI=true adds -Werror.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake ninja-build pkg-config libvulkan-dev mesa-vulkan-drivers vulkan-tools
  vulkan-validationlayers glslang-tools glslang-dev spirv-tools libglm-dev libglfw3-dev
  libtinygltf-dev nlohmann-json3-dev libstb-dev libopenimageio-dev openimageio-tools
  libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev libembree-dev libcli11-dev libfmt-dev
  xvfb xauth imagemagick python3-matplotlib
  python3-distributed python3-dask python3-tqdm python3-numpy python3-openimageio python3-pytest)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "dev.sh: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

build() {
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRAIO_WERROR=$werror >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS" "$@"
}

cmd=${1:-}
[ $# -gt 0 ] && shift
case "$cmd" in
  render)
    install_missing
    build --target raio
    out=raio-f9.png
    "$BUILD_DIR/apps/raio/raio" render paper:f9 --width 1024 --height 1024 -o "$out" "$@"
    ;;
  test)
    install_missing
    build
    # Validation layers print to stdout and keep the exit code; the tests count messages through
    # a debug messenger instead, so nothing is set here but the test runner.
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "$@"
    ;;
  *)
    echo "usage: tools/dev.sh render [raio render options] | test [ctest options]" >&2
    exit 2
    ;;
esac
