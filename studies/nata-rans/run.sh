#!/usr/bin/env bash
# The seed's central result (issue "RANS-coupled aeroelastic runs"): the NATA wing released from
# h = -0.02 m into the running tunnel, structure and RANS flow advanced together (lco couple) until
# the motion settles. Velocity sweep 12-20 m/s (the paper's Fig. 7) and, at 18 m/s, the paper's
# methodology table (its Figs. 11-16).
#
# Usage: studies/nata-rans/run.sh [--jobs N] [--t-end S] [NAME ...]
#   NAME: u12 u14 u16 u18 u20 qs18 theo18 linear18 coulomb18 none18 euler18 (the paper's
#   release), big12 big14 big16 big17 big18 big20 big22 big26 bigqs18 bigeuler18 (released at
#   0.2 rad), near16.25 near16.5 (released at 0.2 rad too), half18 half26 (big18, big26 at half the step),
#   coarse18 fine18 coarse26 fine26 (big18, big26 on a coarser and a finer grid)
#   (default: all but big22 big26 near* half* coarse* fine*)
# Each run writes studies/nata-rans/out/NAME/ (history.csv, coupling.csv, summary.json, plots) and
# is skipped if its summary exists; a run killed half way resumes from its checkpoint.
# Then studies/nata-rans/tables.py prints the tables of RESULTS.md.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
lco="${LCO:-$root/build/bin/lco}"  # LCO=path runs another binary (e.g. a copy, while build/ is rebuilt)
out="$here/out"
mkdir -p "$out"
jobs=1
t_end=20
names=()
while [ $# -gt 0 ]; do
  case $1 in
    --jobs) jobs=$2; shift 2 ;;
    --t-end) t_end=$2; shift 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[ ${#names[@]} -eq 0 ] && names=(u18 qs18 theo18 euler18 none18 coulomb18 linear18 u12 u14 u16 u20 big18 bigqs18 big12 big14
  big16 big20)

args_of() {
  case $1 in
    u12) echo "--velocity 12 --model sa" ;;
    u14) echo "--velocity 14 --model sa" ;;
    u16) echo "--velocity 16 --model sa" ;;
    u18) echo "--velocity 18 --model sa" ;;
    u20) echo "--velocity 20 --model sa" ;;
    qs18) echo "--velocity 18 --model quasi-steady" ;;
    theo18) echo "--velocity 18 --model theodorsen" ;;
    linear18) echo "--velocity 18 --model sa --structure linear" ;;
    coulomb18) echo "--velocity 18 --model sa --damping coulomb" ;;
    none18) echo "--velocity 18 --model sa --damping none" ;;
    euler18) echo "--velocity 18 --model euler" ;;
    # A large release (pitch 0.2 rad): the LCO branch beyond the basin of the equilibrium.
    big12|big14|big16|big17|big18|big20|big22|big26) echo "--velocity ${1#big} --model sa --h0 0 --alpha0 0.2" ;;
    # Near the onset (issue "identified ROM"): as big*, 16.25 and 16.5 m/s. (A release at 0.11 rad
    # decays at both with RANS as with the ROM, which does so up to 17 m/s: inside the basin of
    # the equilibrium, it tells nothing of the fold.)
    near16.25|near16.5) echo "--velocity ${1#near} --model sa --h0 0 --alpha0 0.2" ;;
    # The RANS-coupled runs' own time-step error (issue "identified ROM"): big18, big26 at half the step.
    half18|half26) echo "--velocity ${1#half} --model sa --h0 0 --alpha0 0.2 --set coupling.steps_per_cycle=200" ;;
    # Their grid error (issue "identified ROM"): big18, big26 on a grid 0.7 and 1.4 times the seed's
    # 300 x 40 (200 cells on the airfoil) in each direction.
    coarse18|coarse26) echo "--velocity ${1#coarse} --model sa --h0 0 --alpha0 0.2 --set cfd.ni=210 --set cfd.nj=28 --set cfd.airfoil_cells=140" ;;
    fine18|fine26) echo "--velocity ${1#fine} --model sa --h0 0 --alpha0 0.2 --set cfd.ni=420 --set cfd.nj=56 --set cfd.airfoil_cells=280" ;;
    bigqs18) echo "--velocity 18 --model quasi-steady --h0 0 --alpha0 0.2" ;;
    bigeuler18) echo "--velocity 18 --model euler --h0 0 --alpha0 0.2" ;;
    *) echo "unknown run $1" >&2; exit 2 ;;
  esac
}

run() {
  local name=$1 dir="$out/$1"
  [ -f "$dir/summary.json" ] && return 0
  local resume=()
  [ -f "$dir/checkpoint.bin" ] && resume=(--resume)
  # One thread per run: runs go side by side (--jobs) on the two cores.
  # shellcheck disable=SC2046
  OMP_NUM_THREADS=1 "$lco" couple "$root/models/nata.toml" $(args_of "$name") --t-end "$t_end" \
    "${resume[@]}" --out "$dir" >"$out/$name.out" 2>"$out/$name.log" || true
  echo "$name: $(head -3 "$out/$name.out" | tr '\n' ' ')"
}
export -f run args_of
export lco root out t_end
printf '%s\n' "${names[@]}" | xargs -P "$jobs" -I{} bash -c 'run {}'
