#!/usr/bin/env bash
# The two set-up commands of the README, from a clean clone on Debian 12:
#   tools/dev.sh render [raio render options]   install what is missing, build, render paper:f9
#   tools/dev.sh test                           install what is missing, build, run every test
# and the sanitizer jobs CI runs after them:
#   tools/dev.sh sanitize [ctest options]       clang + ASan + UBSan build (build-asan), every
#                                               test with leak detection
#   tools/dev.sh fuzz [seconds]                 the glTF fuzz target on that build (default 60 s)
# BUILD_DIR (default build; build-asan for sanitize/fuzz) and JOBS (default: all cores) may be
# set. CI=true adds -Werror. ccache is used when it is installed.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake ninja-build pkg-config libvulkan-dev mesa-vulkan-drivers vulkan-tools
  vulkan-validationlayers glslang-tools glslang-dev spirv-tools libglm-dev libglfw3-dev
  libtinygltf-dev nlohmann-json3-dev libstb-dev libopenimageio-dev openimageio-tools
  libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev libembree-dev libcli11-dev libfmt-dev
  xvfb xauth imagemagick python3-matplotlib libdraco-dev help2man
  python3-distributed python3-dask python3-tqdm python3-numpy python3-openimageio python3-pytest
  python3-dev python3-pybind11)
# Only the sanitizer jobs need these (libFuzzer and the sanitizer runtimes come with clang).
SANITIZE_PACKAGES=(clang-14 libclang-rt-14-dev llvm-14)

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

JOBS=${JOBS:-$(nproc)}
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

# Unity builds: both builds are from scratch on CI, where compiling the same headers in each of
# ~100 files was most of their time (targets that cannot be unified opt out in their CMakeLists).
UNITY=(-DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16)

build() {
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRAIO_WERROR=$werror "${UNITY[@]}" "${LAUNCHER[@]}" >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS" "$@"
}

# One clang build serves both sanitizer jobs: ASan + UBSan (every UB report fatal) at -O1
# (compiles twice as fast as -O3; the tests' run time is dominated by lavapipe and the
# uninstrumented libraries), with libFuzzer coverage instrumentation for fuzz_gltf. No
# Embree benchmark: no test runs it.
build_sanitized() {
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "${UNITY[@]}" "${LAUNCHER[@]}" \
    -DRAIO_SANITIZE=address,undefined -DRAIO_FUZZ=ON -DRAIO_BUILD_BENCH=OFF >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS" "$@"
}

# Leaks fail the run; the suppressions name only the Vulkan validation layer's own leaks.
sanitizer_env() {
  export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:strict_init_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
  # Keeps dlclose()d libraries mapped, so leaks inside them are named (tests/sanitizer/).
  export LD_PRELOAD="$(cd "$BUILD_DIR" && pwd)/tests/libraio_keep_loaded.so${LD_PRELOAD:+:$LD_PRELOAD}"
  command -v llvm-symbolizer-14 >/dev/null && export ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer-14)
  return 0
}

cmd=${1:-}
[ $# -gt 0 ] && shift
case "$cmd" in
  render)
    BUILD_DIR=${BUILD_DIR:-build}
    install_missing
    build --target raio
    out=raio-f9.png
    "$BUILD_DIR/apps/raio/raio" render paper:f9 --width 1024 --height 1024 -o "$out" "$@"
    ;;
  test)
    BUILD_DIR=${BUILD_DIR:-build}
    install_missing
    build
    # Validation layers print to stdout and keep the exit code; the tests count messages through
    # a debug messenger instead, so nothing is set here but the test runner.
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "$@"
    ;;
  sanitize)
    BUILD_DIR=${BUILD_DIR:-build-asan}
    PACKAGES+=("${SANITIZE_PACKAGES[@]}")
    install_missing
    build_sanitized
    sanitizer_env
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "$@"
    ;;
  fuzz)
    BUILD_DIR=${BUILD_DIR:-build-asan}
    seconds=${1:-60}
    PACKAGES+=("${SANITIZE_PACKAGES[@]}")
    install_missing
    build_sanitized --target fuzz_gltf
    sanitizer_env
    # New inputs go to a scratch corpus, never into the repository; a crash, a leak, an input
    # running over 10 s or over the memory limit stops the run and leaves its reproducer in
    # $BUILD_DIR/fuzz-findings (add it to tests/fuzz/corpus once fixed).
    work="$BUILD_DIR/fuzz-corpus"
    findings="$BUILD_DIR/fuzz-findings"
    mkdir -p "$work" "$findings"
    "$BUILD_DIR/tests/fuzz/fuzz_gltf" -fork="$JOBS" -ignore_crashes=0 -ignore_timeouts=0 -ignore_ooms=0 \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 \
      -malloc_limit_mb=2048 -max_len=65536 -dict=tests/fuzz/gltf.dict -print_final_stats=1 \
      -artifact_prefix="$findings/" "$work" tests/fuzz/corpus 2>&1 | grep -v '^  NEW_FUNC'
    ;;
  *)
    echo "usage: tools/dev.sh render [raio render options] | test [ctest options] | sanitize [ctest options] | fuzz [seconds]" >&2
    exit 2
    ;;
esac
