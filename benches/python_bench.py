"""Speed of the Python package against its targets (issue 22), medians of
repeated runs: the five-link's 201-step sweep with the whole catalogue
(numpy conversion included, target 1 ms), its sensitivities 201 steps x 30
joint coordinates (target 5 ms), and 10^5 Monte Carlo tolerance samples
against the CLI running the same analysis (target: no more than 10 %
slower).

Run from the repository root after `pip install .` and `cargo build
--release`:  python benches/python_bench.py [SAMPLES]
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time
import timeit

import hpopt

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.chdir(root)
samples = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
cli = os.environ.get("HPOPT_CLI", os.path.join(root, "target", "release", "hpopt"))

geo = hpopt.load("configs/five_link.toml")


def median_ms(f, number, repeat=21):
    return statistics.median(timeit.repeat(f, number=number, repeat=repeat)) / number * 1e3


sweep = median_ms(lambda: geo.sweep(), 20)
print(f"sweep, 201 steps, whole catalogue ({len(geo.metrics)} curves): {sweep:.3f} ms (target 1 ms)")
coords = geo.coordinates
sens1 = median_ms(lambda: geo.sensitivity(metrics=["camber_deg"], coordinates=coords), 5)
print(f"sensitivities 201 x {len(coords)}, camber: {sens1:.3f} ms (target 5 ms)")
sens = median_ms(lambda: geo.sensitivity(coordinates=coords), 3, repeat=11)
print(f"sensitivities 201 x {len(coords)}, every metric: {sens:.3f} ms")

g, t = "configs/five_link.toml", "configs/tolerances.toml"
py, sh = [], []
for _ in range(3):
    t0 = time.perf_counter()
    hpopt.tolerance(g, t, samples=samples)
    py.append(time.perf_counter() - t0)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([cli, "tolerance", g, "--tolerances", t, "--samples", str(samples), "--out", os.path.join(d, "o")],
                       check=True, capture_output=True)
        sh.append(time.perf_counter() - t0)
p, c = statistics.median(py), statistics.median(sh)
print(f"Monte Carlo, {samples} samples: Python {p:.2f} s, CLI {c:.2f} s ({(p / c - 1) * 100:+.1f} %; target at most +10 %)")
