#!/usr/bin/env python3
"""Interleaved rounds: per kernel, ROUNDS rounds of [pinocchio variants..., ours], each run ~0.3 s."""
import subprocess, re, statistics, json, sys, time
import os
OURS = os.environ.get("OURS", os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../target/release/examples/kernel_loop"))
ROUNDS = int(sys.argv[1]) if len(sys.argv) > 1 else 15
REV = len(sys.argv) > 2 and sys.argv[2] == "rev"
OUT = "results_rev.json" if REV else "results.json"
# (label, argv, N) ; N chosen for ~0.3 s per run from a pilot run
PAIRS = {
  "rnea": [("pino_base rnea", ["./bench_base", "rnea"], 150000),
           ("pino_native rnea", ["./bench_native", "rnea"], 150000),
           ("pino_lib rnea", ["./bench_lib", "rnea"], 150000),
           ("ours rnea", [OURS, "rnea"], 420000)],
  "crba/mm": [("pino_base crba", ["./bench_base", "crba"], 230000),
              ("pino_base crba_sym", ["./bench_base", "crba_sym"], 210000),
              ("pino_native crba", ["./bench_native", "crba"], 230000),
              ("pino_lib crba", ["./bench_lib", "crba"], 230000),
              ("ours mm", [OURS, "mm"], 600000)],
  "aba/fd": [("pino_base aba", ["./bench_base", "aba"], 60000),
             ("pino_base aba_world", ["./bench_base", "aba_world"], 70000),
             ("pino_base fdchol", ["./bench_base", "fdchol"], 75000),
             ("pino_native aba", ["./bench_native", "aba"], 60000),
             ("pino_native aba_world", ["./bench_native", "aba_world"], 70000),
             ("pino_native fdchol", ["./bench_native", "fdchol"], 75000),
             ("pino_lib aba", ["./bench_lib", "aba"], 60000),
             ("pino_lib aba_world", ["./bench_lib", "aba_world"], 70000),
             ("pino_lib fdchol", ["./bench_lib", "fdchol"], 75000),
             ("ours fd", [OURS, "fd"], 220000)],
}
pat = re.compile(r":\s*([0-9.]+) ns/iter")
def run(argv, n):
    p = subprocess.run(argv + [str(n)], capture_output=True, text=True, check=True)
    m = pat.search(p.stdout + p.stderr)
    return float(m.group(1))
res = {}
for kern, runs in PAIRS.items():
    res[kern] = {lab: [] for lab, _, _ in runs}
    for r in range(ROUNDS):
        for lab, argv, n in (runs[::-1] if REV else runs):
            res[kern][lab].append(run(argv, n))
    print(kern, "done", time.strftime("%H:%M:%S"), flush=True)
json.dump(res, open(OUT, "w"), indent=1)
