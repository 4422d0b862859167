#!/usr/bin/env python3
"""The tables of studies/sweep/RESULTS.md from the sweeps' summary.json files.
Usage: tables.py OUT_DIR  (the folder holding mc-analytic/ and mc-rom/)"""
import json
import os
import sys

out = sys.argv[1]
for name in ("mc-analytic", "mc-rom"):
    path = os.path.join(out, name, "summary.json")
    if not os.path.exists(path):
        continue
    s = json.load(open(path))
    c = s["counts"]
    print(f"## {name}: {c['done']} done, {c['failed']} failed, {c['skipped']} skipped of {c['total']}")
    t = s.get("throughput")
    if t:
        print(f"throughput: {t['points_per_second']:.3g} points/s ({t['workers']} workers, {t['wall_seconds']:.1f} s)")
    print("| output | n | empty | mean | std | 5 % | 50 % | 95 % | min | max |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for k, o in s["outputs"].items():
        f = lambda v: "" if v is None else f"{v:.4g}"
        print(f"| {k} | {o['n']} | {o['empty']} | {f(o.get('mean'))} | {f(o.get('std'))} | {f(o.get('q05'))} | "
              f"{f(o.get('q50'))} | {f(o.get('q95'))} | {f(o.get('min'))} | {f(o.get('max'))} |")
    print("\n| requirement | pass | fail | pass rate | 95 % interval |")
    print("|---|---|---|---|---|")
    for r in s["requirements"]:
        lo, hi = r["interval_95"] or (None, None)
        rate = r["pass_rate"]
        print(f"| {r['name']} | {r['pass']} | {r['fail']} | {rate:.3f} | {lo:.3f}-{hi:.3f} |" if rate is not None
              else f"| {r['name']} | {r['pass']} | {r['fail']} | | |")
    sens = s["sensitivity"].get("fold_velocity_m_s", [])
    print("\n| factor | Spearman rho of the fold speed |")
    print("|---|---|")
    for e in sens:
        rho = e["rho"]
        print(f"| {e['factor']} | {'' if rho is None else f'{rho:+.3f}'} |")
    w = s.get("worst_points", {}).get("points", [])[:3]
    for p in w:
        print(f"worst: index {p['index']} fold {p['value']:.3f} m/s, inputs "
              + ", ".join(f"{k.split('.')[-1]}={v:.4g}" for k, v in p["inputs"].items()))
    print()
