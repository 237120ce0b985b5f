#!/usr/bin/env bash
# Renders the chapter 7-8 pictures of docs/gallery.md and measures the cost study of
# figs 7.10 and 8.2: one gridless step of a sphere (fig. 7.2); the wall of spheres
# through 60 simulated frames, gridded, partly and fully gridless, and by SELMA
# (figs 7.3-7.8, 8.1); then render time and peak memory against the number of advected
# frames for gridless (march step = cell and = cell/10), SELMA and SELMA with a map of
# half the cell, plotted with gnuplot from the measured table; and fig. 8.3's shot, the
# bunny cloud carried through a wake by SELMA. About 25 minutes on 2 cores.
#   scripts/gallery_advection.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# Strips with ImageMagick, plots with gnuplot (Debian's packages).
source scripts/gallery_setup.sh gnuplot
out=docs/images/gallery
work=build/gallery-advection   # renders, logs and the measured table, kept for a look
rm -rf "$work"
mkdir -p "$out" "$work"
felt="$PWD/build/felt"
root="$PWD"

# Fig. 7.2: one gridless step through divergence-free Gaussian noise (and the sphere before).
(cd "$work" && "$felt" run "$root/examples/gridless_step.felt" --set dt=0 --set name=sphere --set size=300 2> sphere.log)
(cd "$work" && "$felt" run "$root/examples/gridless_step.felt" --set name=step --set size=300 2> step.log)
montage "$work/sphere.png" "$work/step.png" -tile 2x1 -geometry 300x300+1+1 -background '#111' "$out/fig7_2_gridless_step.png"

# Figs 7.3-7.8 and 8.1: the velocity of 60 frames first, then each way of advecting.
wall() { (cd "$work" && "$felt" run "$root/examples/wall.felt" "$@"); }
wall --set mode=simulate 2> "$work/simulate.log"
wall --set frames=0 --set name=fig7_3 2> /dev/null
wall --set gridded=60 --set name=fig7_4 2> /dev/null
wall --set gridded=59 --set name=fig7_5 2> /dev/null
wall --set gridded=50 --set name=fig7_6 2> /dev/null
wall --set gridded=50 --set fine=true --set name=fig7_7 2> /dev/null
wall --set fine=true --set name=fig7_8 2> /dev/null
wall --set method=selma --set fine=true --set name=fig8_1 2> /dev/null
wall --set method=selma2 --set fine=true --set name=fig8_1_selma2 2> /dev/null
for f in fig7_3 fig7_4 fig7_5 fig7_6 fig7_7 fig7_8 fig8_1 fig8_1_selma2; do cp "$work/$f.png" "$out/${f}_wall.png"; done
montage "$work"/fig7_{3,4,5,6,7,8}.png "$work"/fig8_1.png "$work"/fig8_1_selma2.png -tile 4x2 -geometry 240x240+1+1 \
  -background '#111' "$out/fig7_wall_all.png"

# Fig. 8.3's shot: the bunny cloud (ch. 3) carried by SELMA through a wake.
(cd "$work" && "$felt" run "$root/examples/wake.felt" --set name=wake 2> wake.log)
./build/felt run examples/bunny_cloud.felt --set output="$work/bunny_still.png" 2> /dev/null
./build/felt run examples/bunny_cloud.felt --set wake="$work/wake" --set output="$work/bunny_wake.png" 2> "$work/bunny_wake.log"
montage "$work/bunny_still.png" "$work/bunny_wake.png" -tile 2x1 -geometry 480x360+1+1 -background '#111' "$out/fig8_3_bunny_wake.png"

# Figs 7.10 and 8.2: wall time and peak memory of a run (60 velocity frames read, the
# advection, one 320x320 render) against the number of frames advected.
table="$work/cost.dat"
echo "# frames gridless_s gridless_MiB gridless_fine_s gridless_fine_MiB selma_s selma_MiB selma_finemap_s selma_finemap_MiB" > "$table"
measure() {  # prints "seconds MiB" of one run
  local t="$work/time.txt"
  /usr/bin/time -f "%e %M" -o "$t" "$felt" run "$root/examples/wall.felt" --set velocity="$work/wall_vel" \
    --set name="$work/cost" "$@" 2> /dev/null > /dev/null
  awk '{printf "%s %.0f", $1, $2 / 1024}' "$t"
}
for n in 1 2 5 10 20 30 45 60; do
  row="$n $(measure --set frames=$n) $(measure --set frames=$n --set fine=true)"
  row="$row $(measure --set frames=$n --set fine=true --set method=selma)"
  row="$row $(measure --set frames=$n --set fine=true --set method=selma --set mapcell=0.04)"
  echo "$row" | tee -a "$table"
done
cp "$table" docs/images/gallery/advection_cost.dat
gnuplot <<PLOT
set terminal pngcairo size 900,380 font "DejaVu Sans,10"
set datafile commentschars "#"
set key top left
set grid
set xlabel "frames advected"
set output "$out/fig7_10_gridless_cost.png"
set multiplot layout 1,2 title "Gridless advection: a 320x320 render of the wall of spheres (2 cores)"
set ylabel "time (s)"
plot "$table" using 1:2 with linespoints lw 2 title "gridless, step = cell", \
     "$table" using 1:4 with linespoints lw 2 title "gridless, step = cell/10"
set ylabel "peak memory (MiB)"
plot "$table" using 1:3 with linespoints lw 2 title "gridless, step = cell", \
     "$table" using 1:5 with linespoints lw 2 title "gridless, step = cell/10"
unset multiplot
set output "$out/fig8_2_selma_cost.png"
set multiplot layout 1,2 title "Gridless advection and SELMA (step = cell/10)"
set ylabel "time (s)"
set logscale y
plot "$table" using 1:4 with linespoints lw 2 title "gridless", \
     "$table" using 1:6 with linespoints lw 2 title "SELMA", \
     "$table" using 1:8 with linespoints lw 2 title "SELMA, map cell/2"
unset logscale y
set ylabel "peak memory (MiB)"
plot "$table" using 1:5 with linespoints lw 2 title "gridless", \
     "$table" using 1:7 with linespoints lw 2 title "SELMA", \
     "$table" using 1:9 with linespoints lw 2 title "SELMA, map cell/2"
unset multiplot
PLOT
cat "$table"
