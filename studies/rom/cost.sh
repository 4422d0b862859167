#!/usr/bin/env bash
# Result 5 of studies/rom: what the ROM costs against the RANS-coupled runs it replaces, measured
# in one run on one machine (ratios; the machine is noisy, so the absolute seconds are not the
# result). Times:
#   - the ROM bifurcation diagram over 10-24 m/s (lco branch: both branches, folds, Floquet
#     multipliers and the marched seeds; no marching checks, which lco branch's default adds and
#     the demo runs), best of 3, without and with its plots;
#   - the nonlinear fit of the shipped ROM (lco rom fit training/nata-sa-2ms
#     training/nata-sa-couple18);
#   - a RANS-coupled run's first second at 18 m/s from alpha0 = 0.2 rad (246 steps of the LCO
#     transient), scaled to the 2952 steps of a 12 s LCO run (the runs of studies/nata-rans);
# and reads the training's cost from training/nata-sa-2ms/campaign.json and the wall time of the
# RANS-coupled run behind training/nata-sa-couple18 (its dataset.json).
# Usage: studies/rom/cost.sh   (about 3 minutes; one flow-solver thread, as the studies' runs)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
lco="${LCO:-$root/build/bin/lco}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
diagram() {  # best wall time of 3 runs of lco branch with the given extra flags
  local best=1e9 t t0
  for i in 1 2 3; do
    rm -rf "$tmp/branch"
    t0=$(now)
    $lco branch "$root/models/nata.toml" --aero "rom:$root/models/nata-sa.rom.json" --from 10 --to 24 \
      --check-marching 0 "$@" --out "$tmp/branch" >/dev/null 2>&1
    t=$(awk -v a="$t0" -v b="$(now)" 'BEGIN{print b-a}')
    best=$(awk -v a="$best" -v b="$t" 'BEGIN{print (b<a)?b:a}')
  done
  echo "$best"
}
best=$(diagram --no-plots)
plotted=$(diagram)
t0=$(now)
$lco rom fit "$root/training/nata-sa-2ms" "$root/training/nata-sa-couple18" --structure nonlinear --no-plots \
  --out "$tmp/fit" >/dev/null 2>&1 || true
fit=$(awk -v a="$t0" -v b="$(now)" 'BEGIN{print b-a}')
t0=$(now)
OMP_NUM_THREADS=1 $lco couple "$root/models/nata.toml" --model sa --velocity 18 --alpha0 0.2 --h0 0 --t-end 1 \
  --no-plots --out "$tmp/couple" >/dev/null 2>&1
couple=$(awk -v a="$t0" -v b="$(now)" 'BEGIN{print b-a}')
steps=$(python3 -c "import json;print(json.load(open('$tmp/couple/summary.json')).get('steps', 246))" 2>/dev/null || echo 246)
campaign=$(python3 -c "
import json;c=json.load(open('$root/training/nata-sa-2ms/campaign.json'))
print(c['record_seconds_total'])")
lco_record=$(python3 -c "
import json;print(json.load(open('$root/training/nata-sa-couple18/dataset.json'))['wall_seconds'])")
python3 - "$best" "$fit" "$couple" "$steps" "$campaign" "$plotted" "$lco_record" <<'PY'
import sys
diagram, fit, couple, steps, campaign, plotted, lco_record = map(float, sys.argv[1:])
run = couple / steps * 2952
print(f"ROM bifurcation diagram 10-24 m/s (best of 3):   {diagram:10.3f} s  (result files, no plots)")
print(f"  the same with its two PNG plots:               {plotted:10.3f} s  (ratios below: {run * 100 / plotted:.3g} for the sweep)")
print(f"ROM fit (nonlinear, 12 + 1 records, 2 held out): {fit:10.3f} s")
print(f"RANS-coupled run, {steps:.0f} steps measured:          {couple:10.1f} s")
print(f"  one 12 s RANS-coupled LCO run (2952 steps):    {run:10.0f} s")
print(f"  a sweep of 100 such runs:                      {100 * run:10.0f} s")
print(f"training campaign (sum of record wall times):    {campaign:10.0f} s")
print(f"  the RANS-coupled LCO record (half18's run):     {lco_record:10.0f} s")
campaign += lco_record
print(f"ratio: one RANS-coupled run / ROM diagram         {run / diagram:10.3g}")
print(f"ratio: 100-velocity RANS sweep / ROM diagram      {100 * run / diagram:10.3g}")
print(f"ratio: sweep / (training + fit + diagram)         {100 * run / (campaign + fit + diagram):10.3g}")
PY
