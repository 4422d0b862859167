#!/usr/bin/env bash
# The sweeps study (studies/sweep/RESULTS.md): the cam fit whose covariance the Monte Carlo
# samples, the 1000-point Monte Carlo of the NATA case with Jones-Wagner aerodynamics and with the
# RANS-trained ROM, then the throughput (throughput.sh) and the kill -9 checks (kill.sh).
# Usage: studies/sweep/run.sh [--jobs N]     (from anywhere; runs from the repository root)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
lco="${LCO:-$root/build/bin/lco}"
jobs=2
[ "${1:-}" = "--jobs" ] && jobs=$2
out="$here/out"
mkdir -p "$out"
"$lco" fit-cam training/nata_pitch_loadtest.csv --order 4 --no-plots --out "$out/cam" >"$out/cam.log" 2>&1
for name in mc-analytic mc-rom; do
  "$lco" sweep "$here/$name.toml" --jobs "$jobs" --out "$out/$name" || true
  "$lco" sweep export "$out/$name" --format csv --output "$out/$name/points.csv"
done
python3 "$here/tables.py" "$out"
