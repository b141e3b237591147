#!/usr/bin/env bash
# Renders every Khronos sample model of ../shared/assets/gltf (or $1) on the CPU and on Vulkan
# and writes docs/assets-gallery.png (CPU) plus the per-model images under $OUT (default
# /tmp/raio-assets). The models stay where they are (each with its licence); only the
# screenshot goes into docs/. Usage: tools/render_assets.sh [ASSET_DIR] [extra raio render options]
set -euo pipefail
cd "$(dirname "$0")/.."
ASSETS=${1:-../shared/assets/gltf}
[ $# -gt 0 ] && shift
OUT=${OUT:-/tmp/raio-assets}
RAIO=${RAIO:-build/apps/raio/raio}
SKY=$OUT/sky.exr
mkdir -p "$OUT"
# A plain sky for the gallery: blue above the horizon, dark ground below (made with oiiotool).
oiiotool --pattern fill:top=0.25,0.45,0.9:bottom=0.9,0.85,0.8 512x128 3 -o "$OUT/sky_top.exr"
oiiotool --pattern fill:top=0.35,0.3,0.25:bottom=0.05,0.05,0.05 512x128 3 -o "$OUT/sky_bottom.exr"
oiiotool "$OUT/sky_top.exr" "$OUT/sky_bottom.exr" --mosaic 1x2 -o "$SKY"
tiles=()
for f in $(find "$ASSETS" -name '*.gltf' -o -name '*.glb' | sort); do
  name=$(basename "${f%.*}")
  for b in cpu vulkan; do
    "$RAIO" render "$f" --backend "$b" --width 320 --height 320 --spp 4 --environment "$SKY" --ambient env \
      --tonemap pbr-neutral -q -o "$OUT/$name-$b.png" "$@"
  done
  tiles+=(-label "$name" "$OUT/$name-cpu.png")
done
montage "${tiles[@]}" -tile 5x -geometry 320x320+4+4 -font DejaVu-Sans -pointsize 16 docs/assets-gallery.png
echo "wrote docs/assets-gallery.png and $OUT/*-{cpu,vulkan}.png"
