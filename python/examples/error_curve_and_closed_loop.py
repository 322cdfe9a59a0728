# %% [markdown]
# # bks from Python: one operator's error curve and one closed-loop run
#
# Run as a script (`python python/examples/error_curve_and_closed_loop.py`) or cell by cell in an
# editor that understands `# %%` cells. It writes `operator_error.png` and `closed_loop.png` into
# the current directory. (The pytest suite runs it with matplotlib's Agg backend.)

# %%
import math

import matplotlib

if __name__ == "__main__":
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import bks

# %% [markdown]
# ## The BKS operator with the paper's shape parameters on f(x) = sin(2πx)
# `approx` calls the Python function once per quadrature node (never per x), then evaluates the
# coefficient form on all 2001 points with the GIL released.

# %%
x = np.linspace(0.0, 1.0, 2001)
f = lambda t: math.sin(2 * math.pi * t)  # noqa: E731
exact = np.sin(2 * np.pi * x)
fig, ax = plt.subplots(figsize=(7, 4))
for name, n, params in [("bk", 6, {}), ("bks", 6, {"lambdas": [-2, 4, 5.5, 4, -2]}), ("bk", 40, {}), ("bks", 40, {})]:
    op = bks.Operator(name, n, **params)
    err = op.approx(f, x) - exact
    ax.plot(x, err, label=f"{name}, n = {n}: max |error| {np.max(np.abs(err)):.3f}")
ax.set_xlabel("x")
ax.set_ylabel("L_n(f; x) − f(x)")
ax.set_title("Approximation error on sin(2πx)")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig("operator_error.png", dpi=100)

# %% [markdown]
# ## One closed-loop run: SPEC §4 case 2 on the PUMA 560, BKS-smooth controller
# `simulate` returns the command's metrics and the whole recording as numpy arrays.

# %%
sim = bks.simulate(2, "bks-smooth")  # the 10-s reference run
fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
for j in range(3):
    a1.plot(sim.t, 1e3 * (sim.q[:, j] - sim.q_d[:, j]), label=f"joint {j + 1}")
    a2.plot(sim.t, sim.d[:, j], lw=0.8, label=f"D, joint {j + 1}")
    a2.plot(sim.t, sim.d_hat[:, j], "--", lw=0.8, label=f"D̂, joint {j + 1}")
a1.set_ylabel("tracking error, mrad")
a1.set_title(f"case {sim.case}, {sim.controller}: disturbance-window RMS error (joint 1) {1e3 * sim.metrics.window_rms_error[0]:.2f} mrad")
a1.legend(fontsize=8)
a2.set_ylabel("disturbance, rad/s²")
a2.set_xlabel("t, s")
fig.tight_layout()
fig.savefig("closed_loop.png", dpi=100)
print("max |e| per joint (rad):", sim.metrics.max_error)
