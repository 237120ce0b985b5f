#!/usr/bin/env bash
# Renders the chapter-6 pictures of docs/gallery.md: the hot and cold
# gases gridded and gridless (figs 6.1-6.5, with an animated side-by-side preview) and
# the buoyant flow around a slab (fig. 6.6). About 20 minutes on 2 cores.
#   scripts/gallery_fluids.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# Frame strips and the animation are put together with ImageMagick (Debian's package).
source scripts/gallery_setup.sh
out=docs/images/gallery
work=build/gallery-fluids   # the frames themselves, kept for a look
rm -rf "$work"
mkdir -p "$out" "$work/grid" "$work/free" "$work/slab" "$work/side"

# Figs 6.1-6.5: 120 frames at 50^3, rendered every 4th frame, densities gridded and gridless.
hotcold() { ./build/felt run examples/hotcold.felt --frames 1-120 --set renderevery=4 --set size=256 --set save=false "$@"; }
hotcold --set name="$work/grid/hotcold" 2> "$work/grid.log"
hotcold --set gridless=true --set name="$work/free/hotcold" 2> "$work/free.log"
# strip DIR OUT: frames 20, 40, ..., 120 side by side.
strip() {
  local files=()
  for f in 0020 0040 0060 0080 0100 0120; do files+=("$1/hotcold.$f.png"); done
  montage "${files[@]}" -tile 6x1 -geometry 160x160+1+1 -background '#111' "$2"
}
strip "$work/grid" "$out/fig6_1_hotcold_gridded.png"
cp "$work/grid/hotcold.0080.png" "$out/fig6_2_hotcold_gridded_frame80.png"
strip "$work/free" "$out/fig6_3_hotcold_gridless.png"
cp "$work/free/hotcold.0080.png" "$out/fig6_4_hotcold_gridless_frame80.png"
for f in "$work"/grid/hotcold.*.png; do
  n=$(basename "$f")
  montage "$f" "$work/free/$n" -tile 2x1 -geometry 192x192+1+1 -background '#111' "$work/side/$n"
done
montage "$work"/side/hotcold.{0040,0080,0120}.png -tile 1x3 -geometry +0+1 -background '#111' "$out/fig6_5_gridded_vs_gridless.png"
convert -delay 12 -loop 0 "$work"/side/hotcold.*.png "$out/fig6_5_gridded_vs_gridless.gif"

# Fig. 6.6: frames 11, 29, 74, 124 and 200 of 200, gridless density, closed box, slab.
./build/felt run examples/slab.felt --set size=300 --set name="$work/slab/slab" 2> "$work/slab.log"
montage "$work"/slab/slab.{0011,0029,0074,0124,0200}.png -tile 5x1 -geometry 200x300+1+1 -background white "$out/fig6_6_slab.png"
grep -h "^frame 120 \|^frame 200 " "$work"/*.log
