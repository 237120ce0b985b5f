"""Issue 28: how far the march's gridded shadows are from exact ones, by grid resolution.

The default scene (examples/pyroclastic_sphere.felt) is rendered with exact shadows
(a light march from every lit point) and with shadow grids of each resolution given;
for each it prints the render's time and the luminance of its opaque pixels (alpha >
0.5) against the exact render's, overall and over the darkest third of them. Run:

    PYTHONPATH=build/python /usr/bin/python3 bench/shadow_grid_accuracy.py [RES ...]
        [--width 320 --height 240]
"""

import argparse
import os
import tempfile
import time

import numpy as np

import felt


def luminance(img):
    return img[..., 0] * 0.2126 + img[..., 1] * 0.7152 + img[..., 2] * 0.0722


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("resolutions", type=int, nargs="*", default=[32, 48, 64, 96, 128])
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=240)
    args = ap.parse_args()
    scene = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "examples", "pyroclastic_sphere.felt"))
    os.chdir(tempfile.mkdtemp())  # the script's own render lands here
    v = felt.run(scene, {"width": args.width, "height": args.height})
    # The script's own settings of its render().
    common = dict(emission=(0.03, 0.035, 0.05), scattering=(0.95, 0.95, 0.95), lights=v["lights"], kappa=1,
                  step=0.01, shadowstep=0.02)
    t = time.time()
    exact = felt.render(v["cam"], v["density"], v["bounds"], shadows="exact", **common)
    print(f"exact shadows: {time.time() - t:.2f} s")
    lum = luminance(exact)
    opaque = exact[..., 3] > 0.5
    dark = lum[opaque] <= np.sort(lum[opaque])[lum[opaque].size // 3]
    for res in args.resolutions:
        t = time.time()
        img = felt.render(v["cam"], v["density"], v["bounds"], shadows="grid", shadowres=res, **common)
        seconds = time.time() - t
        g = luminance(img)
        overall = g[opaque].sum() / lum[opaque].sum() - 1
        darkest = g[opaque][dark].sum() / lum[opaque][dark].sum() - 1
        print(f"shadowres {res:4d}: {seconds:6.2f} s, overall {100 * overall:+.2f}%, darkest third {100 * darkest:+.2f}%")


if __name__ == "__main__":
    main()
