"""Plans the paper's simulation case and plots it (matplotlib, an optional dependency).

    python python/examples/plot_paper.py [OUT.png]
"""

import pathlib
import sys

import numpy as np

import craneplan

ROOT = pathlib.Path(__file__).resolve().parents[2]

plan = craneplan.plan(ROOT / "examples" / "paper-simulation.toml")
print(f"{plan.status}: {plan.samples} samples of {plan.sample_period} s, arrives at {plan.arrival_time} s")
print(f"N* - 1 proven infeasible: {plan.certificate['farkas']['proven']}")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("no plot: matplotlib is not installed (pip install matplotlib)", file=sys.stderr)
    sys.exit(0)

tr = plan.trajectory
fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 8))
for ax, (key, label, scale) in zip(
    axes,
    [("x", "x [m]", 1.0), ("v", "v [m/s]", 1.0), ("a", "a [m/s²]", 1.0), ("theta", "θ [deg]", 180 / np.pi)],
):
    if key == "a":  # held over each sample
        ax.step(tr["t"], tr[key] * scale, where="post")
    else:
        ax.plot(tr["t"], tr[key] * scale)
    ax.set_ylabel(label)
    ax.grid(True, alpha=0.3)
axes[-1].set_xlabel("t [s]")
fig.suptitle(f"paper-simulation.toml: minimum-time plan, {plan.arrival_time} s")
out = sys.argv[1] if len(sys.argv) > 1 else "paper-simulation.png"
fig.savefig(out, dpi=120)
print(f"plot written to {out}")
