#!/usr/bin/env bash
# The consumer-project test: install the build into a temporary prefix, build a small project
# against it twice (CMake package, pkg-config), render with it, and check the images equal the
# installed raio's pixel for pixel; the installed raio draws a chart (its data found beside the
# executable). Usage: run.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/raio include/raio/engine/renderer.h include/raio/kernels/shared/layout.h share/raio/charts.py; do
  [ -e "$prefix/$f" ] || { echo "run.sh: $f was not installed" >&2; exit 1; }
done
config=$(find "$prefix" -name RaioConfigVersion.cmake)
[ -n "$config" ] || { echo "run.sh: no RaioConfigVersion.cmake" >&2; exit 1; }

cmake -S "$here" -B "$work/cmake" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/cmake" >"$work/build.log" || { cat "$work/build.log"; exit 1; }

pc=$(dirname "$(find "$prefix" -name raio.pc)")
export PKG_CONFIG_PATH=$pc
[ "$(pkg-config --modversion raio)" = "$("$prefix/bin/raio" --version | head -1 | cut -d' ' -f2)" ] ||
  { echo "run.sh: raio.pc's version differs from raio --version" >&2; exit 1; }
# shellcheck disable=SC2046
vk=()
pkg-config --print-requires raio | grep -q '^vulkan' && vk=(-DCONSUMER_HAS_VULKAN=1)
${CXX:-c++} -O1 "${vk[@]}" "$here/consumer.cpp" -o "$work/consumer-pc" $(pkg-config --cflags --libs raio)

args=(paper:f9 32 24 2)
"$work/cmake/consumer" "${args[0]}" "$work/cmake.exr" "${args[@]:1}"
"$work/consumer-pc" "${args[0]}" "$work/pc.exr" "${args[@]:1}"
"$prefix/bin/raio" render "${args[0]}" --width 32 --height 24 --spp 2 --backend cpu --threads 1 -q \
  --aov depth,normal,albedo,primid -o "$work/cli.exr"
idiff -q -fail 0 -warn 0 "$work/cli.exr" "$work/cmake.exr"
idiff -q -fail 0 -warn 0 "$work/cli.exr" "$work/pc.exr"

env -u RAIO_DATA_DIR "$prefix/bin/raio" profile paper:f8 --backend cpu --threads 1 --runs 1 --warmup 0 \
  --width 8 --height 8 -q --chart "$work/chart.svg"
grep -q "<svg" "$work/chart.svg"
echo "run.sh: consumer (CMake package and pkg-config) == installed raio render; installed chart drawn"
