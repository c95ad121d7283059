"""hpopt from Python: the paper's five-link (DETC2008-49243).

Loads the reference five-link, plots camber against travel (when
matplotlib is installed), computes the exact gradient of the camber RMS
with respect to A5.z and B5.z (checked against central differences), and
runs the A5/B5 relocation study.

Run from the repository root:  python examples/python/five_link.py [OUT_DIR]
(OUT_DIR, default examples/python/out, receives camber.png).
"""

import math
import os
import sys

import numpy as np

import hpopt

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
os.chdir(root)
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("examples", "python", "out")

geo = hpopt.load("configs/five_link.toml")
print(geo)

# 1. The bump sweep: one numpy array per catalogue metric.
curves = geo.sweep()
travel, camber = curves["travel_mm"], curves["camber_deg"]
print(f"camber at design {camber[travel == 0][0]:+.4f} deg, "
      f"from {camber.min():+.3f} to {camber.max():+.3f} deg over {travel[0]:+.0f}..{travel[-1]:+.0f} mm")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(travel, camber)
    ax.set_xlabel("wheel travel, mm (bump +)")
    ax.set_ylabel("camber, deg (top-out +)")
    ax.set_title(geo.name)
    ax.grid(True)
    fig.savefig(os.path.join(out, "camber.png"), dpi=120, bbox_inches="tight")
    print(f"wrote {os.path.join(out, 'camber.png')}")
except ImportError:
    print("(matplotlib is not installed: no plot)")

# 2. The gradient of the camber RMS over the sweep, RMS of (camber - design
#    camber) as the A5/B5 study defines it, with respect to A5.z and B5.z,
#    from the exact sensitivities (chain rule), against central differences.
steps = (-100.0, 100.0), 41


def camber_rms(g):
    c = g.sweep(travel=steps[0], steps=steps[1], metrics=["camber_deg"])["camber_deg"]
    dev = c - c[len(c) // 2]
    return math.sqrt(float(np.mean(dev**2))), dev


rms, dev = camber_rms(geo)
s = geo.sensitivity(metrics=["camber_deg"], coordinates=["A5.z", "B5.z"], travel=steps[0], steps=steps[1])
for c in s.coordinates:
    d = s.of("camber_deg", c)
    grad = float(np.mean(dev * (d - d[len(d) // 2]))) / rms
    z = geo.points[c.split(".")[0]][2]
    h = 1e-3
    fd = (camber_rms(geo.with_points({c: z + h}))[0] - camber_rms(geo.with_points({c: z - h}))[0]) / (2 * h)
    print(f"d(camber RMS)/d{c} = {grad:+.6e} deg/mm (central difference {fd:+.6e})")
    assert abs(grad - fd) <= 1e-6 * max(1.0, abs(grad)), (grad, fd)

# 3. The A5/B5 relocation study (hpopt run configs/a5_b5_relocation.toml).
r = hpopt.run("configs/a5_b5_relocation.toml")
o = r.objective
print(f"study {r.summary['study']}: camber RMS {o['baseline']:.4f} -> {o['optimum']:.4f} deg")
for name, a, b in zip(r.variables, r.x0, r.x):
    print(f"  {name}: {a:.3f} -> {b:.3f} mm")
assert abs(o["baseline"] - rms) < 1e-12, (o["baseline"], rms)
