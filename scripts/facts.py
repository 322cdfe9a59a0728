#!/usr/bin/env python3
"""Prints the facts behind README "What we found" from a `bks validate` summary.json.

    python3 scripts/facts.py REPORT_DIR/summary.json

Every number the README's table cites is printed here, from the run's own summary (verdicts,
outcome counts per claim, the decisive comparisons of C2/C3 per reading and loop, C1's rows,
C4/C5 tallies, C6, C7's fitted rates, C8's cost model and timing ratios), so the table can be
re-written from any full run. Standard library only.
"""
import json
import sys
from collections import Counter


def pct(x):
    return f"{100 * x:+.1f} %"


def iv(c):
    lo, hi = c.get("ci_lo"), c.get("ci_hi")
    return f"median diff {c['median_diff']:.4g} [{lo:.4g}, {hi:.4g}], n = {c['n']}" if lo is not None else f"median diff {c['median_diff']:.4g}, n = {c['n']}"


def main(path):
    d = json.load(open(path))
    m = d["metrics"]
    t = d["timings"]
    print(f"# {d.get('tool')} quick={d.get('quick')} total {t.get('total', float('nan')):.1f} s")
    for c in d["claims"]:
        out = Counter()
        for k in c["comparisons"]:
            r = k.get("interval") or k["result"]
            out[r["outcome"]] += 1
        print(f"\n## {c['id']} — {c['verdict_kind']}: {sum(out.values())} comparisons {dict(out)}")
    print("\n## C2 (disturbance-attributable window error, rad), per reading × loop: better/worse/no clear")
    c2 = m["c2_comparisons"]
    for key in sorted({(x["reading"], x["loop"], x["baseline"]) for x in c2}):
        rows = [x for x in c2 if (x["reading"], x["loop"], x["baseline"]) == key]
        n = Counter(x["outcome"] for x in rows)
        print(f"{key[0]:>13} {key[1]:>6} vs {key[2]:<11} {dict(n)}")
        for x in rows:
            if x["case"] == "2":
                print(f"      case 2 noise {x['noise']:>3}: {x['candidate_median']*1e3:.2f} vs {x['baseline_median']*1e3:.2f} mrad, {iv(x)} ({x['outcome']})")
    print("\n## C3, per metric × reading × loop × noise (medians candidate vs raw)")
    for x in m["c3_comparisons"]:
        metric = x["metric"].split(" [")[0].replace("start-up ", "")
        print(f"{metric:>16} {x['reading']:>13} {x['loop']:>6} noise {x['noise']:>3}: {x['candidate_median']:.4g} vs {x['baseline_median']:.4g} ({x['outcome']})")
    for cid in ("C4", "C5"):
        print(f"\n## {cid} comparisons: chain vs baseline, medians")
        for c in d["claims"]:
            if c["id"] != cid:
                continue
            for k in c["comparisons"]:
                f = dict(k["factors"])
                r = k.get("interval") or k["result"]
                print(f"{f.get('regime', ''):>26} {f.get('baseline', ''):>8} {f.get('quantity', ''):>12} {f.get('interval', ''):>9}: {r['candidate_median']:.3g} vs {r['baseline_median']:.3g} ({r['outcome']})")
            print(c["evidence"] if isinstance(c["evidence"], str) else json.dumps(c["evidence"]))
    print("\n## C1 rows (max abs error on the held-out grid; [free shape parameters])")
    for r in m["c1_table1"]:
        print(f"{r['function']:>14} n = {r['n']:>2} {r['variant']:>8} {r['label']:>12} [{r['free_shape_parameters']}]: {r['max_abs_error_held_out']:.4g} (endpoint {r['endpoint_error']:.4g}; paper {r.get('paper')})")
    print("distance to the BKS family:")
    print(json.dumps(m.get("c1_distance_to_bks_family"), indent=1))
    print("\n## C6"); print(json.dumps(m["c6"], indent=1))
    print("\n## C7 fitted rates")
    for x in m["c7_moment_correction"]:
        print(f"{x['family']:>12} k = {x['k']}: rate {x['rate']:.3f} [{x['rate_ci'][0]:.3f}, {x['rate_ci'][1]:.3f}], sup|D| at n = {x['n'][-1]}: {x['sup_abs_d'][-1]:.3g} (trivial bound {x['trivial_bound'][-1]:.3g})")
    print("\n## C8 flops per step and timing ratios (timings.c8.*)")
    print(json.dumps(m["c8_estimator_flops_per_step"]))
    for k in sorted(t):
        if k.startswith("c8.") and "time_ratio" in k:
            print(f"{k}: {t[k]:.3f}")
    lp = m["loop_picture"]
    print("\n## loop picture")
    for k, v in sorted(lp.get("per_loop_estimator", {}).items()):
        print(f"{k}: dc {v['dc_gain_estimate_error_to_error']:.5g}, radius {v['spectral_radius']:.6f}, delay {v['group_delay_samples']}")


if __name__ == "__main__":
    path = sys.argv[1] if len(sys.argv) > 1 else "summary.json"
    try:
        main(path)
    except BrokenPipeError:  # e.g. `| head`: stop quietly
        sys.stderr.close()
        sys.exit(0)
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError) as e:
        print(f"facts.py: {path}: not a readable bks validate summary.json ({type(e).__name__}: {e})", file=sys.stderr)
        sys.exit(2)
