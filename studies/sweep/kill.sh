#!/usr/bin/env bash
# kill -9 in the middle of a sweep, then the same command again: the store must end identical
# (same rows, same values) to an uninterrupted sweep's. With threads (the sweep's process
# killed) and under mpirun (one worker rank killed: mpirun ends the job; the store keeps what
# rank 0 had committed). Usage: studies/sweep/kill.sh   (needs studies/sweep/out/cam from run.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
lco="${LCO:-$root/build/bin/lco}"
out="$here/out"
spec="$here/kill.toml"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rm -rf "$out/kill-whole" "$out/kill-threads" "$out/kill-mpi"
count() { python3 -c "import sqlite3,sys; print(sqlite3.connect('file:$1/sweep.db?mode=ro', uri=True).execute('select count(*) from points').fetchone()[0])" 2>/dev/null || echo 0; }
wait_for() {  # wait_for DIR N: until the store holds N points
  while [ "$(count "$1")" -lt "$2" ]; do sleep 0.2; done
}

"$lco" sweep "$spec" --jobs 2 --no-plots --out "$out/kill-whole" >/dev/null 2>&1
echo "uninterrupted: $(count "$out/kill-whole") points"

"$lco" sweep "$spec" --jobs 2 --no-plots --out "$out/kill-threads" >/dev/null 2>&1 &
pid=$!
wait_for "$out/kill-threads" 50
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
echo "threads: killed (kill -9) with $(count "$out/kill-threads") points stored"
"$lco" sweep "$spec" --jobs 2 --no-plots --out "$out/kill-threads" >/dev/null 2>&1
python3 "$here/compare_stores.py" "$out/kill-whole/sweep.db" "$out/kill-threads/sweep.db"

mpirun -q -np 2 "$lco" sweep "$spec" --no-plots --out "$out/kill-mpi" >/dev/null 2>&1 &
mpi=$!
wait_for "$out/kill-mpi" 50
# The worker: the lco process whose MPI rank is 1.
worker=""
for p in $(pgrep -f "$lco sweep $spec"); do
  if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then worker=$p; fi
done
[ -n "$worker" ] || { echo "no worker rank found" >&2; exit 1; }
kill -9 "$worker"
wait "$mpi" 2>/dev/null || true
echo "mpi: rank 1 killed (kill -9), mpirun ended the job with $(count "$out/kill-mpi") points stored"
mpirun -q -np 2 "$lco" sweep "$spec" --resume --no-plots --out "$out/kill-mpi" >/dev/null 2>&1
python3 "$here/compare_stores.py" "$out/kill-whole/sweep.db" "$out/kill-mpi/sweep.db"
