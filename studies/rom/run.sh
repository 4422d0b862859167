#!/usr/bin/env bash
# The identified aerodynamic ROM of the NATA section (issue "identified nonlinear aerodynamic ROM").
#   1. ground truth: Jones-Wagner records (CVODE) fitted, frequency response and fold checked;
#   2. the SA ROMs from the shipped campaign training/nata-sa-2ms and the RANS-coupled LCO record
#      training/nata-sa-couple18: linear, nonlinear (the shipped models/nata-sa.rom.json) and the
#      "floor" (order 2 on the single 18 m/s both-multisine);
#   3. their LCOs by time marching (lco simulate) at the velocities of the RANS-coupled runs,
#      the coupled scheme's own time-step error (lco couple with the analytic Jones-Wagner flow
#      module against lco simulate), and the bifurcation diagrams (lco branch);
#   4. tables.py prints the tables of RESULTS.md.
# Usage: studies/rom/run.sh            (about two minutes; results in studies/rom/out/)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
lco="${LCO:-$root/build/bin/lco}"
cd "$root"  # Relative paths, so that the nonlinear fit is byte for byte models/nata-sa.rom.json.
out="${OUT:-studies/rom/out}"  # OUT=studies/rom/out-4ms with TRAINING=training/nata-sa
mkdir -p "$out/lco"
case=models/nata.toml
training="${TRAINING:-training/nata-sa-2ms}"  # TRAINING=training/nata-sa: the first campaign (4.06 ms)
# Beside the forced motions, one RANS-coupled LCO (18 m/s at the campaign's step; RESULTS.md
# section 8): `lco train from-run studies/nata-rans/out/half18 --case models/nata.toml --out
# training/nata-sa-couple18`. EXTRA= (empty) fits the forced motions alone, as section 7 did.
extra="${EXTRA-training/nata-sa-couple18}"

# 1. Ground truth.
[ -f "$out/jones/campaign.json" ] || $lco train run studies/rom/jones/plan.toml --out "$out/jones"
rm -rf "$out/jones-fit"
$lco rom fit "$out/jones" --out "$out/jones-fit" >"$out/jones-fit.log" 2>&1
$lco rom info "$out/jones-fit/model.rom.json" --k 0.04:0.45:0.01 --json >"$out/jones-fit/info.json"

# 2. The SA ROMs (fits exit 1 when held-out records fail the pass marks: kept and reported).
for s in linear nonlinear; do
  rm -rf "$out/$s"
  $lco rom fit "$training" $extra --structure $s --out "$out/$s" >"$out/$s.log" 2>&1 || true
done
rm -rf "$out/floor"
$lco rom fit "$training/records/both-multisine_U18_sa" --order 2 --out "$out/floor" \
  >"$out/floor.log" 2>&1 || true
cmp -s "$out/nonlinear/model.rom.json" models/nata-sa.rom.json ||
  echo "note: models/nata-sa.rom.json differs from this run's nonlinear fit (dates, paths or a change)"

# 3. LCOs by marching from the large release (alpha0 = 0.2 rad), as the RANS-coupled runs.
models=("theodorsen" "quasi-steady" "rom:$out/linear/model.rom.json" "rom:$out/nonlinear/model.rom.json"
        "rom:$out/floor/model.rom.json" "rom:$out/jones-fit/model.rom.json")
names=(theodorsen quasi-steady linear nonlinear floor jones-fit)
for i in "${!models[@]}"; do
  for u in 16 16.25 16.5 17 18 20 22 26; do  # the RANS-coupled velocities
    d="$out/lco/${names[$i]}-$u"
    rm -rf "$d"
    $lco simulate "$case" --aero "${models[$i]}" --velocity $u --alpha0 0.2 --h0 0 --t-end 40 --no-plots \
      --out "$d" >"$d.log" 2>&1 || true
  done
  rm -rf "$out/branch-${names[$i]}"
  $lco branch "$case" --aero "${models[$i]}" --from 10 --to 26 --out "$out/branch-${names[$i]}" \
    >"$out/branch-${names[$i]}.log" 2>&1 || true
done
# The coupled scheme's time-step error: the analytic flow module coupled as RANS is.
rm -rf "$out/coupled-theodorsen18"
OMP_NUM_THREADS=1 $lco couple "$case" --model theodorsen --velocity 18 --alpha0 0.2 --h0 0 --t-end 20 \
  --no-plots --out "$out/coupled-theodorsen18" >"$out/coupled-theodorsen18.log" 2>&1
OUT="$out" python3 "$here/tables.py"
