#!/usr/bin/env bash
# Renders the chapter 5 picture of docs/gallery.md: a sphere carved by five random flat
# blades, whole (each piece its colour) and exploded (fig. 5.1), and times knifecut with
# and without pruning at 5 and 8 blades. About 3 minutes on 2 cores.
#   scripts/gallery_cutting.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v montage >/dev/null || {
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends imagemagick
}
cmake --preset release >/dev/null
cmake --build --preset release --target felt_cli
out=docs/images/gallery
work=build/gallery-cutting
rm -rf "$work"
mkdir -p "$out" "$work"
./build/felt run examples/knife.felt --set name="$work/knife" 2> "$work/knife.log" | tee "$work/count.txt"
montage "$work/knife_whole.png" "$work/knife_exploded.png" -tile 2x1 -geometry 360x360+1+1 -background white "$out/fig5_1_knife.png"
for blades in 5 8; do
  for prune in true false; do
    /usr/bin/time -f "blades $blades, prune $prune: %e s, %M KB" ./build/felt run examples/knife.felt --set pictures=false \
      --set blades=$blades --set prune=$prune
  done
done
