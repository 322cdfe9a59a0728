"""The Python side of the `approx` per-point benchmark (issue 19, benches/README.md).

Times ``bks.Operator("bk", n).approx(math.exp, x)`` — preparation from a Python callable plus
evaluation at 10⁶ numpy points (GIL released) — and prints one JSON line per n: the median over
15 repetitions of the time per point, ns. The Rust side (`approx_per_point.rs`) times the same
call on the same points. Run with a release build of the wheel:
    BKS_PY_PROFILE=release bash python/ci.sh   # or: pip install ./python
    target/py-venv/bin/python python/bench/approx_per_point.py
"""

import json
import math
import time

import numpy as np

import bks

x = ((np.arange(1_000_000) + 0.5) * 0.6180339887498949) % 1.0  # the criterion bench's points
for n in (6, 40, 1000):
    op = bks.Operator("bk", n)
    times = []
    for _ in range(15):
        t0 = time.perf_counter()
        out = op.approx(math.exp, x)
        times.append(time.perf_counter() - t0)
    assert out.shape == x.shape
    med = sorted(times)[len(times) // 2]
    print(json.dumps({"side": "python", "operator": "bk", "n": n, "points": x.size, "ns_per_point": round(med / x.size * 1e9, 2)}))
