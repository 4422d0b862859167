#!/usr/bin/env bash
# Flow-solver validation: NACA 0012 at Re 6e6 against the NASA TMR numbers on a grid family (SA,
# SST), the far-field distance, NACA 0015 polars at the NATA condition (SA, SST, k-eps, Euler) on
# the seed grid and a finer one, and the artificial-compressibility parameter. Builds nothing:
# uses build/bin/lco. Writes out/ (one folder per polar, logs, timings.csv, tables.md, plots) and
# prints the tables (out/tables.md, quoted in RESULTS.md).
#
# Usage: studies/cfd-validation/run.sh [--quick] [--keep] [SECTION ...]
#   SECTION: grid farfield nata nata-ke beta nata-fine (default: all, in that order; out/ is
#   cleared only when all sections run), and the post-stall sections nata-stall,
#   nata-fine-polar, nata-stall-fine, nata-fine-euler and nata-fine-2 (only when named: an hour of machine
#   time or more each, nata-fine-euler ~45 min;
#   tables from stall_report.py in out/stall_tables.md). --quick: the two coarsest 0012 levels, fewer angles and betas, no fine
#   NATA grid (a few minutes; to check the script, not for the numbers); with nata-stall: SA
#   only, 16 and 20 deg, 20 c/U.
#   LCO=path runs another binary (e.g. a copy, while build/ is rebuilt).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
lco=${LCO:-$root/build/bin/lco}
case=$root/models/nata.toml
out=$here/out
[ -x "$lco" ] || { echo "run.sh: $lco not found (build first: scripts/setup)" >&2; exit 2; }

quick=0
keep=0
sections=()
for a in "$@"; do
  case $a in
    --quick) quick=1 ;;
    --keep) keep=1 ;;
    grid | farfield | nata | nata-ke | beta | nata-fine | nata-stall | nata-fine-polar | nata-stall-fine | nata-fine-euler | nata-fine-2) sections+=("$a") ;;
    *)
      echo "run.sh: unknown argument '$a' (--quick, grid, farfield, nata, nata-ke, beta, nata-fine, nata-stall, nata-fine-polar, nata-stall-fine, nata-fine-euler, nata-fine-2)" >&2
      exit 2
      ;;
  esac
done
if [ ${#sections[@]} -eq 0 ]; then
  sections=(grid farfield nata nata-ke beta nata-fine)
  rm -rf "$out"
fi
mkdir -p "$out"
[ -f "$out/timings.csv" ] || echo "run,seconds,exit_code" >"$out/timings.csv"
echo "quick=$quick" >"$out/mode.txt"

# polar NAME ARGS...: one `lco cfd polar` into out/NAME (log in out/NAME.log). A non-zero exit
# (some angle not converged) is a result, recorded in timings.csv, not a failure of the study.
# --keep: skip a polar whose out/NAME/polar.csv exists (resume an interrupted run).
# The steady sections run with --no-unsteady-fallback (as when they were first run: a point that
# does not converge is reported as such); stall_polar NAME ARGS... computes those points
# time-accurately (the default of lco cfd polar).
fallback=(--no-unsteady-fallback)
stall_polar() {
  local saved=("${fallback[@]}")
  fallback=()
  polar "$@"
  fallback=("${saved[@]}")
}
polar() {
  local name=$1
  shift
  if [ $keep = 1 ] && [ -f "$out/$name/polar.csv" ]; then
    echo "  $name: kept" >&2
    return
  fi
  local t0 rc=0 dt
  t0=$(date +%s.%N)
  rm -rf "${out:?}/$name"
  echo "lco cfd polar models/nata.toml $* ${fallback[*]} --no-plots --out out/$name" >"$out/$name.cmd"
  "$lco" cfd polar "$case" "$@" "${fallback[@]}" --no-plots --out "$out/$name" >"$out/$name.log" 2>&1 || rc=$?
  dt=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  echo "$name,$dt,$rc" >>"$out/timings.csv"
  printf '  %-40s %7s s  exit %d\n' "$name" "$dt" "$rc" >&2
}

# NACA 0012 at Re 6e6: U = Re nu / c = 6e6 * 1.5e-5 / 0.2128 m/s (only Re matters).
u0012=422.9323308270677
n0012=(--velocity "$u0012" --set 'cfd.airfoil="0012"' --set cfd.moment_reference=0.25)
# Grid family, refinement ratio sqrt(2) in each direction (cells x 2 per level); wall spacing
# scaled with the level (4e-6 chords at L3, y+ ~ 0.5-1.5). name ni nj airfoil_cells wall_spacing
levels=("L0 136 34 90 1.1314e-5" "L1 192 48 128 8e-6" "L2 272 68 180 5.6569e-6"
  "L3 384 96 256 4e-6")
[ $quick = 1 ] && levels=("${levels[@]:0:2}")

for section in "${sections[@]}"; do
  case $section in
    grid)
      echo "NACA 0012, Re 6e6, grid family" >&2
      for lv in "${levels[@]}"; do
        read -r name ni nj na ds <<<"$lv"
        g=(--set cfd.ni="$ni" --set cfd.nj="$nj" --set cfd.airfoil_cells="$na"
          --set cfd.wall_spacing="$ds")
        # CFL 200 (the default) fails on L2 and L3 (residual growth from iteration ~110 at 10 deg):
        # 50 there. The steady state does not depend on it (L0: same CL to 8 digits at 50 and 200).
        case $name in L2 | L3) g+=(--set cfd.cfl=50) ;; esac
        # SA and SST at 0, 10, 15 deg on every level (warm-started in that order). Until
        # 2026-12-14 only SA 0-15 on L0-L1, 10-15 on L2, 10 on L3 and SST 10 on L0-L2 were run.
        polar "n0012-sa-$name" --alpha 0,10,15 --model sa "${n0012[@]}" "${g[@]}"
        polar "n0012-sst-$name" --alpha 0,10,15 --model sst "${n0012[@]}" "${g[@]}"
      done
      ;;
    farfield)
      # L2 with the far field at 40 chords: nj 68 -> 76 keeps the geometric ratio (1.207) of the
      # 10-chord grid (ds r^nj ~ R (r - 1)).
      echo "NACA 0012, Re 6e6, far field 40 chords (L2)" >&2
      polar n0012-sa-L2-ff40 --alpha 10 --model sa "${n0012[@]}" --set cfd.ni=272 \
        --set cfd.nj=76 --set cfd.airfoil_cells=180 --set cfd.wall_spacing=5.6569e-6 \
        --set cfd.farfield=40 --set cfd.cfl=50
      ;;
    nata)
      echo "NACA 0015, NATA condition (models/nata.toml), seed grid 300 x 40" >&2
      alphas=-4:20:2
      [ $quick = 1 ] && alphas=-4:20:4
      # Budget per angle 1500 iterations (warm-started attached points converge in 250-1400).
      for m in sa sst; do
        polar "nata-$m-300x40" --alpha "$alphas" --model "$m" --set cfd.max_iterations=1500
      done
      # Euler (no stall to find; slower to converge from the previous angle): every 4 deg.
      polar nata-euler-300x40 --alpha -4:20:4 --model euler --set cfd.max_iterations=1500
      ;;
    nata-ke)
      # Chien's k-eps, which does not converge yet: three angles, 800 iterations each (time).
      echo "NACA 0015, NATA condition, 300 x 40, k-eps" >&2
      polar nata-ke-300x40 --alpha -4,4,12 --model ke --set cfd.max_iterations=800
      ;;
    nata-fine)
      [ $quick = 1 ] && continue
      # Every spacing halved: 600 x 80 cells, 400 on the airfoil, wall spacing 5e-5 chords. CFL 200
      # does not converge here (-4 deg: residual drop 0.36 after 1500 iterations): CFL 50. Only
      # the 2-6 deg secant of the slope (time).
      echo "NACA 0015, NATA condition, 600 x 80" >&2
      polar nata-sa-600x80 --alpha 2,6 --model sa --set cfd.ni=600 --set cfd.nj=80 \
        --set cfd.airfoil_cells=400 --set cfd.wall_spacing=5e-5 --set cfd.max_iterations=1500 \
        --set cfd.cfl=50
      ;;
    nata-stall)
      # Past stall with the time-accurate fallback (cfd.unsteady_* defaults: 40 c/U in steps of
      # 0.05, the first 10 discarded). In sequence, one thread each (OMP_NUM_THREADS=1 from the
      # caller); SA first (the whole polar), then SST, k-eps, Euler.
      echo "NACA 0015, NATA condition, 300 x 40, past stall (time-accurate fallback)" >&2
      if [ $quick = 1 ]; then
        stall_polar stall-sa-300x40 --alpha 16,20 --model sa --set cfd.max_iterations=600 \
          --set cfd.unsteady_time=20 --set cfd.unsteady_transient=5
        continue
      fi
      stall_polar stall-sa-300x40 --alpha -4:20:2 --model sa --set cfd.max_iterations=1500
      # The others (time: 10 min per unsteady point with the defaults on the shared machine) with
      # steps of 0.1 c/U (40 c/U, the first 10 discarded), and only near and past stall every
      # 4 deg (their attached points: the nata section and the k-epsilon section), from 12 deg
      # cold with 3000 iterations.
      cheap=(--set cfd.unsteady_time_step=0.1)
      stall_polar stall-sst-300x40 --alpha 12:20:4 --model sst --set cfd.max_iterations=3000 \
        "${cheap[@]}"
      # k-eps from 6 deg (cold; its attached points below: RESULTS.md "k-eps below stall") to
      # 20 deg every 2 deg, warm-started (2026-12-14: 8 deg and above all go time-accurate).
      stall_polar stall-ke-300x40 --alpha 6:20:2 --model ke --set cfd.max_iterations=3000 \
        "${cheap[@]}"
      stall_polar stall-euler-300x40 --alpha 12:20:4 --model euler --set cfd.max_iterations=1500 \
        "${cheap[@]}"
      ;;
    nata-fine-polar)
      [ $quick = 1 ] && continue
      # 600 x 80 (every spacing halved, CFL 50 as nata-fine), SA 0-16 deg, SST and Euler near
      # 12-16 deg, steady (no fallback: a point costs 4-9 min here; 2026-12-14). The polars go to
      # stall_report.py.
      echo "NACA 0015, NATA condition, 600 x 80, SA, SST, Euler steady polars" >&2
      fine=(--set cfd.ni=600 --set cfd.nj=80 --set cfd.airfoil_cells=400
        --set cfd.wall_spacing=5e-5 --set cfd.cfl=50)
      polar polar-sa-600x80 --alpha 0:16:2 --model sa "${fine[@]}" --set cfd.max_iterations=3000
      # SST near its stall and Euler (as run, with the time that was left): 12-14 deg, then
      # 14-16 deg (14 cold again); Euler 12 deg cold, then 8-12 deg.
      polar polar-sst-600x80 --alpha 12,14 --model sst "${fine[@]}" --set cfd.max_iterations=3000
      polar polar-euler-600x80 --alpha 12 --model euler "${fine[@]}" --set cfd.max_iterations=3000
      polar polar-sst16-600x80 --alpha 14,16 --model sst "${fine[@]}" --set cfd.max_iterations=3000
      polar polar-euler812-600x80 --alpha 8,12 --model euler "${fine[@]}" \
        --set cfd.max_iterations=1500
      ;;
    nata-stall-fine)
      [ $quick = 1 ] && continue
      # 600 x 80 past the steady polar's last angle, SA, time-accurately: 16 deg cold (1000
      # steady iterations), then 18, with a shorter march than the seed grid's (20 c/U in steps
      # of 0.1, the first 5 discarded) for time (2026-12-14).
      echo "NACA 0015, NATA condition, 600 x 80, SA past stall" >&2
      stall_polar stall-sa-600x80 --alpha 16,18 --model sa --set cfd.ni=600 --set cfd.nj=80 \
        --set cfd.airfoil_cells=400 --set cfd.wall_spacing=5e-5 --set cfd.max_iterations=1000 \
        --set cfd.cfl=50 --set cfd.unsteady_time=20 --set cfd.unsteady_transient=5 \
        --set cfd.unsteady_time_step=0.1
      # SST 4-20 deg with the same short march (section 7, 2026-12-14; 0 deg not run: a symmetric
      # point, CL = 0, whose steady residual stalls at 1e-5 and would be marched for nothing);
      # Euler 8 deg cold with the fallback (the time-accurate check of section 7); k-eps 4 and 8
      # deg steady, and 14 deg (for time).
      short=(--set cfd.unsteady_time=20 --set cfd.unsteady_transient=5 --set cfd.unsteady_time_step=0.1)
      fine=(--set cfd.ni=600 --set cfd.nj=80 --set cfd.airfoil_cells=400
        --set cfd.wall_spacing=5e-5 --set cfd.cfl=50)
      stall_polar stall-sst-600x80 --alpha 4,8,12,14,16,20 --model sst "${fine[@]}" \
        --set cfd.max_iterations=3000 "${short[@]}"
      stall_polar stall-euler-600x80 --alpha 8 --model euler "${fine[@]}" \
        --set cfd.max_iterations=1500 "${short[@]}"
      polar polar-ke-600x80 --alpha 4,8 --model ke "${fine[@]}" --set cfd.max_iterations=3000
      # k-eps 14 deg cold with half of the short march (10 c/U, 5 discarded), for time.
      stall_polar stall-ke-600x80 --alpha 14 --model ke "${fine[@]}" --set cfd.max_iterations=3000 \
        --set cfd.unsteady_time=10 --set cfd.unsteady_transient=5 --set cfd.unsteady_time_step=0.1
      # SA 14 and 16 deg cold, steady, with twice section 6's budget.
      polar polar-sa14-600x80 --alpha 14 --model sa "${fine[@]}" --set cfd.max_iterations=6000
      polar polar-sa16-600x80 --alpha 16 --model sa "${fine[@]}" --set cfd.max_iterations=6000
      ;;
    nata-fine-euler)
      [ $quick = 1 ] && continue
      # Why steady Euler fails on 600 x 80 (section 7, 2026-12-14): cold starts at CFL 10 and 50,
      # 4 and 8 deg, the seed grid's wall spacing on 600 x 80, the intermediate 450 x 60, and the
      # seed grid itself; 1500 iterations each, steady (a few minutes in all).
      echo "NACA 0015, NATA condition, Euler on finer grids: the steady iteration" >&2
      g6=(--set cfd.ni=600 --set cfd.nj=80 --set cfd.airfoil_cells=400)
      # With the stall control of that day (every stall halved; `auto` is off for Euler since
      # 2026-12-21), so that these runs still show what it did.
      e=(--model euler --set cfd.max_iterations=1500 --set 'cfd.stall_control="every-stall"')
      polar euler-diag-300x40-a8 --alpha 8 "${e[@]}"
      polar euler-diag-600x80-a8 --alpha 8 "${e[@]}" "${g6[@]}" --set cfd.wall_spacing=5e-5 \
        --set cfd.cfl=50
      polar euler-diag-600x80-a8-cfl10 --alpha 8 "${e[@]}" "${g6[@]}" --set cfd.wall_spacing=5e-5 \
        --set cfd.cfl=10
      polar euler-diag-600x80-a4 --alpha 4 "${e[@]}" "${g6[@]}" --set cfd.wall_spacing=5e-5 \
        --set cfd.cfl=50
      polar euler-diag-600x80-ws1e-4-a8 --alpha 8 "${e[@]}" "${g6[@]}" --set cfd.wall_spacing=1e-4 \
        --set cfd.cfl=50
      polar euler-diag-450x60-a8 --alpha 8 "${e[@]}" --set cfd.ni=450 --set cfd.nj=60 \
        --set cfd.airfoil_cells=300 --set cfd.wall_spacing=7.07e-5 --set cfd.cfl=50
      # The fixed-CFL iterations (no stall control) of euler_diagnosis.cc, if the library is built.
      if [ -f "$root/build/liblcokit_cfd.a" ] && [ -f "$root/build/liblcokit_core.a" ]; then
        g++ -O2 -std=c++20 -fopenmp -I"$root/include" -I/usr/include/eigen3 \
          "$here/euler_diagnosis.cc" "$root/build/liblcokit_cfd.a" "$root/build/liblcokit_core.a" \
          -lfmt -o "$out/euler_diagnosis"
        for run in "4 vanalbada 1500 1500" "8 vanalbada 1500 3000" "4 none 100 3000" \
          "8 none 100 5000" "12 none 100 5000" "16 none 100 5000"; do
          read -r a lim it1 it2 <<<"$run"
          "$out/euler_diagnosis" 600 80 400 5e-5 "$a" "$lim" "$it1" "$it2" 50 \
            "$out/euler_diagnosis_a${a}_${lim}.vtk" >"$out/euler_diagnosis_a${a}_${lim}.out" 2>&1
        done
      else
        echo "run.sh: build/liblcokit_cfd.a not found: euler_diagnosis skipped" >&2
      fi
      ;;
    nata-fine-2)
      [ $quick = 1 ] && continue
      # Section 8 (2026-12-21), about 2.5 hours: Euler's polar on 600 x 80 through lco cfd
      # polar (stall control off for Euler; -4 cold, then each angle warm from the last); seed-grid
      # Euler at CFL 50 past 12 deg; k-eps at a fixed CFL 5 from 8 deg through stall with the
      # short march (at CFL 50 its 12 deg steady iteration blows up: problem 17); SST 16 and 20
      # deg cold with a 40 c/U march.
      g6=(--set cfd.ni=600 --set cfd.nj=80 --set cfd.airfoil_cells=400 --set cfd.wall_spacing=5e-5)
      short=(--set cfd.unsteady_time=20 --set cfd.unsteady_transient=5 --set cfd.unsteady_time_step=0.1)
      echo "NACA 0015, NATA condition: Euler on 600 x 80 and past 12 deg, k-eps and SST through stall" >&2
      polar polar-euler-600x80-off --alpha -4:16:4 --model euler "${g6[@]}" --set cfd.cfl=50 \
        --set cfd.max_iterations=6000
      polar nata-euler-300x40-retry --alpha -4:20:4 --model euler --set cfd.max_iterations=3000
      polar nata-euler-300x40-cfl50 --alpha 12,16,20 --model euler --set cfd.cfl=50 \
        --set cfd.max_iterations=6000
      stall_polar stall-ke-600x80-cfl5 --alpha 8,12,14,16 --model ke "${g6[@]}" --set cfd.cfl=5 \
        --set cfd.max_iterations=4000 "${short[@]}"
      stall_polar stall-ke-600x80-cfl5-b --alpha 16,18,20 --model ke "${g6[@]}" --set cfd.cfl=5 \
        --set cfd.max_iterations=4000 "${short[@]}"
      stall_polar stall-sst-600x80-long --alpha 16,20 --model sst "${g6[@]}" --set cfd.cfl=50 \
        --set cfd.max_iterations=3000 --set cfd.unsteady_time=40 --set cfd.unsteady_transient=10 \
        --set cfd.unsteady_time_step=0.1
      stall_polar stall-sst-600x80-1416 --alpha 14,16 --model sst "${g6[@]}" --set cfd.cfl=50 \
        --set cfd.max_iterations=3000 --set cfd.unsteady_time=40 --set cfd.unsteady_transient=10 \
        --set cfd.unsteady_time_step=0.1
      ;;
    beta)
      echo "NACA 0015, NATA condition, alpha 4, SA: artificial compressibility beta" >&2
      betas=(1 2 5 10 20)
      [ $quick = 1 ] && betas=(1 5 20)
      for b in "${betas[@]}"; do polar "beta-$b" --alpha 4 --model sa --set cfd.beta="$b"; done
      ;;
  esac
done

# Tables (out/tables.md) and the gnuplot script of the plots (out/plots.gp -> out/*.png).
python3 "$here/report.py" "$out" >"$out/tables.md"
python3 "$here/stall_report.py" "$out" >"$out/stall_tables.md"
(cd "$out" && gnuplot plots.gp) || echo "run.sh: gnuplot failed (the tables are written)" >&2
cat "$out/tables.md" "$out/stall_tables.md"
