#!/usr/bin/env bash
# Renders the chapter-3 pictures of docs/gallery.md, as wedges of the examples (chapter 6:
# scripts/gallery_fluids.sh).
#   scripts/gallery.sh [WIDTH HEIGHT]     (default 320 240; takes a few minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
W=${1:-320}
H=${2:-240}
cmake --preset release >/dev/null
cmake --build --preset release --target felt_cli
out=docs/images/gallery
mkdir -p "$out"
run() { ./build/felt run "$@" --set width="$W" --set height="$H"; }
# Fig. 3.3: 0-3 layers, no billow, shown as geometry (and written as meshes).
run examples/bunny_cloud.felt --set billow=0 --set look=solid --wedge layers=0,1,2,3 -o "$out/layers.png"
# Figs. 3.4 and 3.5: the billow wedge with FFT noise and Q = 1, as geometry and as cloud.
run examples/bunny_cloud.felt --set look=solid --wedge billow=0.33,0.5,0.67,1,2 -o "$out/billow_solid.png"
run examples/bunny_cloud.felt --wedge billow=0.33,0.5,0.67,1,2 -o "$out/billow.png"
# Fig. 3.7: no, medium and strong render-time advection, billow = 1.
run examples/bunny_cloud.felt --wedge advection=0,1,2.5 -o "$out/advection.png"
# Fig. 3.8: spatially varying displacement.
run examples/bunny_spatial.felt -o "$out/spatial.png"
# Beyond the notes: the default cloud with multiple scattering (integrator = "volpath")
# beside the march, as rendered and 1.6 stops darker.
run examples/pyroclastic_sphere.felt -o "$out/pyroclastic_march.png"
run examples/pyroclastic_sphere.felt --set integrator=volpath -o "$out/pyroclastic_volpath.png"
run examples/pyroclastic_sphere.felt --set integrator=volpath --set exposure=-1.6 -o "$out/pyroclastic_volpath_exposed.png"
# ... and the bunny cloud (albedo 1) under its blue sky, 2 stops darker.
run examples/bunny_cloud.felt -o "$out/bunny_march.png"
run examples/bunny_cloud.felt --set integrator=volpath --set spp=64 --set exposure=-2 -o "$out/bunny_volpath.png"
# ... and both under a daylight sky (a blue gradient, seen behind them): the sphere at 16
# paths a pixel as traced and denoised, the bunny at 32 denoised.
day=(--set integrator=volpath --set daylight=true --set exposure=-1.6)
run examples/pyroclastic_sphere.felt "${day[@]}" --set spp=16 -o "$out/pyroclastic_daylight_noisy.png"
run examples/pyroclastic_sphere.felt "${day[@]}" --set spp=16 --set denoise=true -o "$out/pyroclastic_daylight.png"
run examples/bunny_cloud.felt "${day[@]}" --set spp=32 --set denoise=true -o "$out/bunny_daylight.png"
# Figs. A.1 and A.2: the phase functions, with what their sampler draws.
./build/felt phaseplot hg 0.99 0.5 -0.5 -0.99 -o "$out/phase_hg.svg"
./build/felt phaseplot ff 3.5 4 4.5 5 --n 1.05 -o "$out/phase_ff.svg"
# Beyond the notes: a CSG union of 200 shapes, rendered on tapes pruned per region.
run examples/csg_union.felt -o "$out/csg_union.png"
