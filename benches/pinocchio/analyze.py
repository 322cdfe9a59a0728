import json, statistics as st, sys
d = json.load(open(sys.argv[1] if len(sys.argv) > 1 else "results.json"))
ours = {"rnea": "ours rnea", "crba/mm": "ours mm", "aba/fd": "ours fd"}
for k, runs in d.items():
    o = runs[ours[k]]
    print(f"\n## {k}  (rounds={len(o)})")
    print(f"| program | min | median | max | median per-round ratio ours/this |")
    print(f"|---|---|---|---|---|")
    for lab, xs in runs.items():
        r = [a / b for a, b in zip(o, xs)]
        print(f"| {lab} | {min(xs):.0f} | {st.median(xs):.0f} | {max(xs):.0f} | {st.median(r):.3f} (range {min(r):.2f}–{max(r):.2f}) |")
