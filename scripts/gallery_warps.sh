#!/usr/bin/env bash
# Renders the chapter 4-5 pictures of docs/gallery.md: the nacelle warp of a sphere into
# two linked tori and a cone (fig. 4.1) and the sphere's texture coordinates carried onto
# them (fig. 4.2); a sphere carved by five random flat blades, whole
# (each piece its colour) and exploded (fig. 5.1); and times knifecut with and without
# pruning at 5 and 8 blades. About 6 minutes on 2 cores.
#   scripts/gallery_warps.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/gallery_setup.sh
out=docs/images/gallery
work=build/gallery-warps
rm -rf "$work"
mkdir -p "$out" "$work"
./build/felt run examples/nacelle.felt --set name="$work/nacelle" 2> "$work/nacelle.log" | tee "$work/nacelle.txt"
montage "$work"/nacelle_{object,reference,warped}.png -tile 3x1 -geometry 300x300+1+1 -background white "$out/fig4_1_nacelle.png"
cp "$work/nacelle_textured.png" "$out/fig4_2_textured.png"
./build/felt run examples/knife.felt --set name="$work/knife" 2> "$work/knife.log" | tee "$work/count.txt"
montage "$work/knife_whole.png" "$work/knife_exploded.png" -tile 2x1 -geometry 360x360+1+1 -background white "$out/fig5_1_knife.png"
for blades in 5 8; do
  for prune in true false; do
    /usr/bin/time -f "blades $blades, prune $prune: %e s, %M KB" ./build/felt run examples/knife.felt --set pictures=false \
      --set blades=$blades --set prune=$prune
  done
done
