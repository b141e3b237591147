#!/usr/bin/env bash
# ThreadSanitizer run of the CPU tests. Debian's libtbb is not instrumented, so TSan cannot see
# oneTBB's own synchronisation and reports every hand-off between its workers as a race
# (9,964 reports on the CPU tests): this script builds oneTBB from Debian's source package (the
# same version as libtbb-dev) with TBB_SANITIZE=thread once, into $TBB_PREFIX, then builds
# Raio with -DRAIO_SANITIZE=thread against it and runs every test that needs no Vulkan device.
#
#   tools/tsan.sh [ctest options]
#
# TBB_PREFIX (default ~/.cache/raio/onetbb-tsan), BUILD_DIR (default build-tsan), JOBS
# (default: all cores). Needs clang-14 and libclang-rt-14-dev (installed if missing, as root),
# dpkg-dev, and deb.debian.org for the source package (through apt, with a private sources
# list: the system's apt configuration is not changed).
set -euo pipefail
cd "$(dirname "$0")/.."

TBB_PREFIX=${TBB_PREFIX:-$HOME/.cache/raio/onetbb-tsan}
BUILD_DIR=${BUILD_DIR:-build-tsan}
JOBS=${JOBS:-$(nproc)}
TBB_VERSION=$(dpkg-query -W -f='${Version}' libtbb-dev 2>/dev/null || true)

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
need=()
for p in clang-14 libclang-rt-14-dev dpkg-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${need[@]}"
fi
[ -n "$TBB_VERSION" ] || { echo "tsan.sh: libtbb-dev is not installed (run tools/dev.sh test first)" >&2; exit 1; }

if [ ! -f "$TBB_PREFIX/.built-$TBB_VERSION" ]; then
  work=$(mktemp -d)
  chmod 755 "$work"  # apt downloads as its own user
  trap 'rm -rf "$work"' EXIT
  echo "tsan.sh: building oneTBB $TBB_VERSION with TBB_SANITIZE=thread into $TBB_PREFIX (once)" >&2
  mkdir -p "$work/lists/partial"
  cat > "$work/sources.list" <<EOF
deb-src http://deb.debian.org/debian bookworm main
deb-src http://deb.debian.org/debian bookworm-updates main
deb-src http://deb.debian.org/debian-security bookworm-security main
EOF
  apt_src=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
           -o "Dir::State::Lists=$work/lists" -o "Dir::Cache::pkgcache=" -o "Dir::Cache::srcpkgcache=")
  apt-get "${apt_src[@]}" update -q
  (cd "$work" && apt-get "${apt_src[@]}" source -q --download-only "onetbb=$TBB_VERSION" &&
     dpkg-source -x --no-check ./*.dsc src >/dev/null)
  cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++-14 -DTBB_SANITIZE=thread \
    -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF \
    -DCMAKE_INSTALL_PREFIX="$TBB_PREFIX" -DCMAKE_INSTALL_LIBDIR=lib >/dev/null
  cmake --build "$work/build" -j "$JOBS"
  rm -rf "$TBB_PREFIX"
  cmake --install "$work/build" >/dev/null
  touch "$TBB_PREFIX/.built-$TBB_VERSION"
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRAIO_SANITIZE=thread \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" \
  -DTBB_DIR="$TBB_PREFIX/lib/cmake/TBB" -DCMAKE_BUILD_RPATH="$TBB_PREFIX/lib" \
  -DRAIO_BUILD_BENCH=OFF -DRAIO_BUILD_VIEWER=OFF >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"

# Every test but those that drive a Vulkan device through lavapipe (its threads are not
# instrumented either; TSan reports on mutexes inside libvulkan_lvp.so) or a window. OpenEXR's
# thread pool (Debian's, uninstrumented) hands work over in ways TSan cannot see, and its
# reports are about OpenEXR's workers: its pool is turned off, OIIO then runs it inline.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
export OPENIMAGEIO_OPTIONS="exr_threads=-1${OPENIMAGEIO_OPTIONS:+,$OPENIMAGEIO_OPTIONS}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" \
  -LE '^(test_vulkan_cross_backend|test_vulkan_executor|test_scenes_cross_backend|test_view|test_profile)$' "$@"
