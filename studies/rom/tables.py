#!/usr/bin/env python3
"""The tables of studies/rom/RESULTS.md from studies/rom/out/ (run.sh) and rans_lcos.csv."""
import cmath
import csv
import json
import math
import os

here = os.path.dirname(os.path.abspath(__file__))
out = os.environ.get("OUT", os.path.join(here, "out"))  # run.sh passes OUT


def load(path):
    with open(path) as f:
        return json.load(f)


def jones_response(a, k):
    """Jones-Wagner Theodorsen, lift slope 2 pi: (cl_pitch, cm_pitch, cl_plunge) as aero/rom_model.cc."""
    ik = 1j * k
    c = 1 - 0.165 * ik / (ik + 0.0455) - 0.335 * ik / (ik + 0.3)
    q = 1 + ik * (0.5 - a)
    clp = math.pi * a * k * k + math.pi * ik + 2 * math.pi * c * q
    cmp_ = 0.5 * math.pi * k * k * (0.125 + a * a) - 0.5 * math.pi * (0.5 - a) * ik + math.pi * (a + 0.5) * c * q
    clh = -math.pi * k * k + 2 * math.pi * c * ik
    return clp, cmp_, clh


def ground_truth():
    info = load(os.path.join(out, "jones-fit", "info.json"))
    a = info["section"]["elastic_axis"]
    worst = 0.0
    for p in info["frequency_response"]:
        ref = jones_response(a, p["k"])
        got = [cmath.rect(p["cl_pitch_gain_per_rad"], math.radians(p["cl_pitch_phase_deg"])),
               cmath.rect(p["cm_pitch_gain_per_rad"], math.radians(p["cm_pitch_phase_deg"])),
               cmath.rect(p["cl_plunge_gain"], math.radians(p["cl_plunge_phase_deg"]))]
        for g, r in zip(got, ref):
            worst = max(worst, abs(g - r) / abs(r))
    poles = [-p["reduced"] for p in info["poles"]]
    print("## 1. Ground truth (Jones-Wagner records)")
    print(f"poles {poles} (Jones: 0.0455, 0.3); largest relative error of the frequency response "
          f"over k 0.04-0.45: {worst:.2e}")
    folds = {}
    for name in ["theodorsen", "jones-fit"]:
        b = load(os.path.join(out, f"branch-{name}", "branch.json"))
        folds[name] = [f["parameter"] for f in b["folds"] if f.get("located")]
    print(f"folds: Jones-Wagner {folds['theodorsen']}, its ROM {folds['jones-fit']}")
    print()


def rans():
    rows = []
    with open(os.path.join(here, "rans_lcos.csv")) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            rows.append(r)
    return rows


def lco(name, u):
    p = os.path.join(out, "lco", f"{name}-{u}", "summary.json")
    if not os.path.exists(p):
        return None
    return load(p)


def fmtu(u):
    return f"{float(u):g}"


def comparison():
    models = ["nonlinear", "linear", "floor", "theodorsen", "quasi-steady"]
    print("## 3./4. LCOs against the RANS-coupled ones (marched from alpha0 = 0.2 rad)")
    print("| U (m/s) | RANS pitch / plunge / f | " + " | ".join(models) + " |")
    print("|---" * (2 + len(models)) + "|")
    for r in rans():
        u = fmtu(r["velocity_m_s"])
        if r["verdict"] != "LCO":
            cells = []
            for m in models:
                s = lco(m, u)
                cells.append("-" if s is None else s["verdict"])
            print(f"| {u} | {r['verdict']} | " + " | ".join(cells) + " |")
            continue
        rp, rh, rf = float(r["pitch_rad"]), float(r["plunge_m"]), float(r["frequency_hz"])
        cells = []
        for m in models:
            s = lco(m, u)
            if s is None or s.get("verdict") != "LCO":
                cells.append("-" if s is None else s.get("verdict", "?"))
                continue
            dp = 100 * (s["pitch_amplitude_rad"] / rp - 1)
            dh = 100 * (s["plunge_amplitude_m"] / rh - 1)
            df = 100 * (s["frequency_hz"] / rf - 1)
            cells.append(f"{dp:+.2f} / {dh:+.2f} / {df:+.2f} %")
        print(f"| {u} | {rp:.4f} rad / {rh:.4f} m / {rf:.3f} Hz | " + " | ".join(cells) + " |")
    print()
    print("Folds of cycles (lco branch, 10-26 m/s):")
    for m in models:
        p = os.path.join(out, f"branch-{m}", "branch.json")
        if os.path.exists(p):
            b = load(p)
            print(f"  {m}: {[round(f['parameter'], 4) for f in b['folds'] if f.get('located')]}")
    print("Near the onset, marched from alpha0 = 0.2 rad (LCO or decaying):")
    for m in models:
        print(f"  {m}: " + ", ".join(f"{u}: {(lco(m, u) or {}).get('verdict', '-')}" for u in ["16", "16.25", "16.5"]))
    print()


def fits():
    print("## 2. The fits (NRMSE of the whole coefficients, per record)")
    for m in ["linear", "nonlinear", "floor"]:
        p = os.path.join(out, m, "fit.json")
        if not os.path.exists(p):
            continue
        f = load(p)
        print(f"{m}: order {f['order']}, terms {f['terms']}, converged {f['converged']}, {f['seconds']:.1f} s, "
              f"static lift slope {f['static_lift_slope_per_rad']:.4g} /rad, poles {['%.4g' % x for x in f['poles_reduced']]}")
        for r in f["records"]:
            print(f"  {r['role']:<9} {r['name']:<32} cl {100 * r['nrmse_cl']:6.2f} %  cm {100 * r['nrmse_cm']:6.2f} %")
    print()


def timestep():
    a = load(os.path.join(out, "lco", "theodorsen-18", "summary.json"))
    b = load(os.path.join(out, "coupled-theodorsen18", "summary.json"))
    print("## The coupled scheme's own error at 18 m/s (Jones-Wagner coupled as RANS is, against CVODE)")
    for k in ["pitch_amplitude_rad", "plunge_amplitude_m", "frequency_hz"]:
        print(f"  {k}: coupled {b[k]:.6g}, marched {a[k]:.6g}: {100 * (b[k] / a[k] - 1):+.3f} %")
    print()


if __name__ == "__main__":
    ground_truth()
    fits()
    comparison()
    timestep()
