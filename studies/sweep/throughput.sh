#!/usr/bin/env bash
# Throughput of lco sweep in points per second, measured in one run on the same spec (200
# Jones-Wagner branch points): 1 thread, 2 threads, mpirun -np 2 (rank 0 stores and computes with
# one thread, rank 1 computes), one after the other; the three stores must be identical.
# Usage: studies/sweep/throughput.sh   (needs studies/sweep/out/cam from run.sh; run it alone)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
lco="${LCO:-$root/build/bin/lco}"
out="$here/out"
spec="$here/throughput.toml"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rm -rf "$out/tp-1" "$out/tp-2" "$out/tp-mpi"
rate() { python3 -c "import json; t = json.load(open('$1/summary.json'))['throughput']; print(f\"{t['points_per_second']:.4g}\")"; }
"$lco" sweep "$spec" --jobs 1 --no-plots --out "$out/tp-1" >/dev/null 2>&1
"$lco" sweep "$spec" --jobs 2 --no-plots --out "$out/tp-2" >/dev/null 2>&1
mpirun -q -np 2 "$lco" sweep "$spec" --jobs 1 --no-plots --out "$out/tp-mpi" >/dev/null 2>&1
r1=$(rate "$out/tp-1"); r2=$(rate "$out/tp-2"); rm=$(rate "$out/tp-mpi")
echo "points/s: 1 thread $r1, 2 threads $r2, mpirun -np 2 $rm"
python3 -c "print(f'ratios to 1 thread: 2 threads {$r2 / $r1:.3f}, mpirun -np 2 {$rm / $r1:.3f}')"
python3 "$here/compare_stores.py" "$out/tp-1/sweep.db" "$out/tp-2/sweep.db"
python3 "$here/compare_stores.py" "$out/tp-1/sweep.db" "$out/tp-mpi/sweep.db"
