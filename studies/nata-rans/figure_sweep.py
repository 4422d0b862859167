#!/usr/bin/env python3
"""The paper's Fig. 7 for the RANS-coupled sweep: LCO pitch and plunge amplitude and frequency
against velocity, from the runs of run.sh (out/NAME/summary.json), beside the analytic branches
of `lco branch` (quasi-steady and Jones-Wagner; stable solid, unstable dashed) and the trend the
paper measured (REFERENCE.md: 0.126 rad, 0.017 m, 2.78 Hz at 18 m/s, growing by about 0.012 rad
and 0.0045 m per 2 m/s, LCO from 14 m/s). Writes figures/sweep.png.

Usage: studies/nata-rans/figure_sweep.py   (runs lco branch into out/ first if needed)
"""
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(HERE, "out")
LCO = os.environ.get("LCO", os.path.join(ROOT, "build", "bin", "lco"))


def branch(aero):
    d = os.path.join(OUT, f"branch-{aero}")
    if not os.path.exists(os.path.join(d, "branch.csv")):
        subprocess.run([LCO, "branch", os.path.join(ROOT, "models", "nata.toml"), "--from", "10",
                        "--to", "24", "--aero", aero, "--no-plots", "--out", d], check=True,
                       stdout=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(os.path.join(d, "branch.csv"))))
    # One data block per run of equal stability (gnuplot breaks lines at blank lines).
    blocks = {"1": [], "0": []}
    last = None
    for r in sorted(rows, key=lambda r: float(r["pitch_amplitude_rad"])):
        s = r["stable"]
        if last is not None and s != last:
            blocks[s].append("")
        blocks[s].append(f'{r["flow.velocity"]} {r["pitch_amplitude_rad"]} '
                         f'{r["plunge_amplitude_m"]} {r["frequency_hz"]}')
        last = s
    for s, lines in blocks.items():
        with open(os.path.join(OUT, f"sweep-{aero}-{'stable' if s == '1' else 'unstable'}.dat"),
                  "w") as f:
            f.write("\n".join(lines) + "\n")


def rans():
    lco, decayed = [], []
    for u in (12, 14, 16, 17, 18, 20):
        p = os.path.join(OUT, f"big{u}", "summary.json")
        if not os.path.exists(p):
            continue
        j = json.load(open(p))
        if j["verdict"] == "LCO":
            lco.append(f'{u} {j["pitch_amplitude_rad"]} {j["plunge_amplitude_m"]} '
                       f'{j["frequency_hz"]}')
        else:
            decayed.append(f"{u} 0 0 NaN")
    with open(os.path.join(OUT, "sweep-rans-lco.dat"), "w") as f:
        f.write("\n".join(lco) + "\n")
    with open(os.path.join(OUT, "sweep-rans-decayed.dat"), "w") as f:
        f.write("\n".join(decayed) + "\n")


def main():
    os.makedirs(OUT, exist_ok=True)
    branch("quasi-steady")
    branch("theodorsen")
    rans()
    png = os.path.join(HERE, "figures", "sweep.png")
    tmp = png + ".tmp.png"
    d = OUT
    script = f"""
set terminal pngcairo size 1500,480 font ",10"
set output "{tmp}"
set multiplot layout 1,3 title "NATA LCO against velocity: RANS-coupled (SA, released at 0.2 rad) and analytic branches"
set grid
set key top left
set xlabel "U (m/s)"
set xrange [10:24]
qs = "#1f77b4"; jw = "#2ca02c"; rans = "#d62728"; paper = "#7f7f7f"
set ylabel "pitch amplitude (rad)"
plot "{d}/sweep-quasi-steady-stable.dat" u 1:2 w l lw 2 lc rgb qs t "quasi-steady, stable", \\
     "{d}/sweep-quasi-steady-unstable.dat" u 1:2 w l lw 2 dt 2 lc rgb qs t "quasi-steady, unstable", \\
     "{d}/sweep-theodorsen-stable.dat" u 1:2 w l lw 2 lc rgb jw t "Jones-Wagner, stable", \\
     "{d}/sweep-theodorsen-unstable.dat" u 1:2 w l lw 2 dt 2 lc rgb jw t "Jones-Wagner, unstable", \\
     [14:20] 0.126 + 0.006 * (x - 18) w l lw 3 lc rgb paper t "paper, measured trend", \\
     "{d}/sweep-rans-lco.dat" u 1:2 w p pt 7 ps 1.8 lc rgb rans t "RANS SA: LCO", \\
     "{d}/sweep-rans-decayed.dat" u 1:2 w p pt 6 ps 1.8 lc rgb rans t "RANS SA: decays"
set ylabel "plunge amplitude (m)"
plot "{d}/sweep-quasi-steady-stable.dat" u 1:3 w l lw 2 lc rgb qs notitle, \\
     "{d}/sweep-quasi-steady-unstable.dat" u 1:3 w l lw 2 dt 2 lc rgb qs notitle, \\
     "{d}/sweep-theodorsen-stable.dat" u 1:3 w l lw 2 lc rgb jw notitle, \\
     "{d}/sweep-theodorsen-unstable.dat" u 1:3 w l lw 2 dt 2 lc rgb jw notitle, \\
     [14:20] 0.017 + 0.00225 * (x - 18) w l lw 3 lc rgb paper notitle, \\
     "{d}/sweep-rans-lco.dat" u 1:3 w p pt 7 ps 1.8 lc rgb rans notitle, \\
     "{d}/sweep-rans-decayed.dat" u 1:3 w p pt 6 ps 1.8 lc rgb rans notitle
set ylabel "LCO frequency (Hz)"
set yrange [1.8:3.2]
plot "{d}/sweep-quasi-steady-stable.dat" u 1:4 w l lw 2 lc rgb qs notitle, \\
     "{d}/sweep-quasi-steady-unstable.dat" u 1:4 w l lw 2 dt 2 lc rgb qs notitle, \\
     "{d}/sweep-theodorsen-stable.dat" u 1:4 w l lw 2 lc rgb jw notitle, \\
     "{d}/sweep-theodorsen-unstable.dat" u 1:4 w l lw 2 dt 2 lc rgb jw notitle, \\
     [14:20] 2.78 w l lw 3 lc rgb paper notitle, \\
     "{d}/sweep-rans-lco.dat" u 1:4 w p pt 7 ps 1.8 lc rgb rans notitle
unset multiplot
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.replace(tmp, png)
    print(png)


if __name__ == "__main__":
    sys.exit(main())
