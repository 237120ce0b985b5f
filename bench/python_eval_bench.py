"""Issue 15's goal: evaluating a procedural field at 10^6 points from Python costs at
most 1.1x the C++ API for the same call.

Python: ``field(points)`` on a float32 (N, 3) array, returning a NumPy array.
C++: ``evaluate_points(program, std::vector<Vec3>)`` on the same points, timed inside
the module (felt._felt._cpp_api_seconds). Rounds interleave the two; the ratio is of
the medians. Run:

    PYTHONPATH=build/python /usr/bin/python3 bench/python_eval_bench.py [--threads N]
"""

import argparse
import statistics
import time

import numpy as np

import felt
from felt import _felt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--threads", type=int, default=0)
    args = ap.parse_args()
    felt.set_threads(args.threads)
    x = felt.identity()
    fields = {
        "cloud (fractal Perlin, 4 octaves, on a sphere)":
            felt.sphere((0, 0, 0), 1) + 0.5 * felt.abs(felt.fractalsum(felt.compose(felt.perlin(), 2 * x), 4)),
        "gradient of the cloud (a vector field)":
            felt.grad(felt.sphere((0, 0, 0), 1) + 0.5 * felt.abs(felt.fractalsum(felt.compose(felt.perlin(), 2 * x), 4))),
    }
    pts = np.random.default_rng(1).uniform(-1.5, 1.5, (args.points, 3)).astype(np.float32)
    print("%d points, %d threads, %d interleaved rounds" % (args.points, felt.threads(), args.rounds))
    for name, f in fields.items():
        f(pts[:10])  # compiles the program once, as the C++ side does before timing
        py_times, cpp_times = [], []
        for _ in range(args.rounds):
            start = time.perf_counter()
            values = f(pts)
            py_times.append(time.perf_counter() - start)
            cpp_times += _felt._cpp_api_seconds(f, pts, 1)
        assert values.shape[0] == args.points
        py, cpp = statistics.median(py_times), statistics.median(cpp_times)
        print("%-48s python %7.1f ms  C++ API %7.1f ms  ratio %.3f  (%.1f M points/s)"
              % (name, py * 1e3, cpp * 1e3, py / cpp, args.points / py * 1e-6))


if __name__ == "__main__":
    main()
