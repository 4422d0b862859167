#!/usr/bin/env bash
# Spot checks of the NATA bifurcation diagrams with the RANS-coupled solver (SA on the seed grid)
# (studies/spot-check/RESULTS.md): the branches of the Jones-Wagner model, of the SA ROM and of
# the quasi-steady model, 10-24 m/s, then RANS-coupled runs started on their predicted cycles.
# Usage: studies/spot-check/run.sh [NAME ...]   NAME: rom18 rom-fold rom-top jw18 jw-fold jw-top qs-fold
#   (default all of those: the ROM of studies/rom section 2), rom8-fold (the fold of the ROM of
#   studies/rom section 8; branch-rom8, cached), rom9-fold (of the shipped ROM, section 9)
# One flow-solver thread per check (OMP_NUM_THREADS=1); each check writes out/NAME/.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
lco="${LCO:-$root/build/bin/lco}"
out="$here/out"
mkdir -p "$out"
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(rom18 jw18 rom-fold qs-fold rom-top jw-top jw-fold)
branch() {  # branch NAME AERO
  [ -f "$out/branch-$1/branch.json" ] || "$lco" branch models/nata.toml --from 10 --to 24 --aero "$2" --no-plots \
    --out "$out/branch-$1" >"$out/branch-$1.out" 2>&1
}
branch rom rom:models/nata-sa.rom.json  # Cached: the ROM of the first checks (see RESULTS.md).
branch jw theodorsen
branch qs quasi-steady
for name in "${names[@]}"; do
  case $name in
    rom18) args=("$out/branch-rom" --at 18) ;;
    jw18) args=("$out/branch-jw" --at 18) ;;
    rom-fold) args=("$out/branch-rom" --points fold) ;;
    qs-fold) args=("$out/branch-qs" --points fold) ;;
    rom-top) args=("$out/branch-rom" --at 24) ;;
    jw-top) args=("$out/branch-jw" --at 24) ;;
    jw-fold) args=("$out/branch-jw" --points fold) ;;
    rom8-fold) branch rom8 rom:models/nata-sa.rom.json; args=("$out/branch-rom8" --points fold) ;;
    rom9-fold) branch rom9 rom:models/nata-sa.rom.json; args=("$out/branch-rom9" --points fold) ;;
    *) echo "unknown check $name" >&2; exit 2 ;;
  esac
  resume=()
  [ -d "$out/$name" ] && resume=(--resume)
  OMP_NUM_THREADS=1 "$lco" spot-check "${args[@]}" --model sa "${resume[@]}" --out "$out/$name" \
    >"$out/$name.out" 2>"$out/$name.log" || true
  echo "$name:"; cat "$out/$name.out"
done
