#!/usr/bin/env bash
# Re-renders the golden images the tests compare against. Look at every image before you
# commit it: a golden image is only as good as the eyes that accepted it.
set -euo pipefail
cd "$(dirname "$0")/.."
RAIO=${RAIO:-build/apps/raio/raio}
"$RAIO" render paper:f9 --width 128 --height 128 --spp 4 --backend cpu -q -o tests/golden/paper_f9_128_4spp.png
"$RAIO" render paper:f8 --width 64 --height 64 --backend cpu -q -o tests/golden/paper_f8_64.png
echo "updated tests/golden/*.png"
