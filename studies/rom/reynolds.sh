#!/usr/bin/env bash
# What the shipped ROM cannot know (studies/rom/RESULTS.md section 10): the Reynolds number. The
# ROM is one model in reduced time for 14-26 m/s, but the RANS section's Reynolds number grows
# with the velocity (2.0e5 to 3.7e5), and with it the lift. This script measures
#   1. the steady SA lift and moment of the seed grid at 2, 4 and 8 degrees at 14, 18, 22 and
#      26 m/s (lco cfd polar: the Reynolds dependence of the section itself);
#   2. what a lift gain does to the ROM's LCO: the shipped ROM with its CL output (C, D and the
#      CL polynomial) scaled by 1 + EPS, marched at 17 and 26 m/s as the RANS-coupled runs
#      (alpha0 = 0.2 rad, h0 = 0, 40 s), against the shipped ROM (the plunge's sensitivity to the
#      lift).
# Usage: studies/rom/reynolds.sh   (about a minute; EPS=0.01 by default)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
lco="${LCO:-$root/build/bin/lco}"
eps="${EPS:-0.01}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case="$root/models/nata.toml"
rom="$root/models/nata-sa.rom.json"

echo "1. steady SA polar of the seed grid (CL / CM about the elastic axis)"
printf '%8s %10s %22s %22s %22s\n' "U (m/s)" "Re" "2 deg" "4 deg" "8 deg"
for u in 14 18 22 26; do
  OMP_NUM_THREADS=1 $lco cfd polar "$case" --alpha 2,4,8 --set flow.velocity=$u --no-plots --out "$tmp/polar$u" \
    >/dev/null 2>"$tmp/polar$u.log"
  python3 - "$tmp/polar$u/polar.json" "$u" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
re = d["conditions"]["reynolds"]
cells = ["%10.5f / %8.5f" % (p["cl"], p["cm"]) for p in d["points"]]
print("%8s %10.3g %s" % (sys.argv[2], re, " ".join("%22s" % c for c in cells)))
PY
done

echo
echo "2. the shipped ROM with its lift scaled by 1 + $eps (pitch / plunge / frequency)"
python3 - "$rom" "$eps" "$tmp/scaled.rom.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = 1.0 + float(sys.argv[2])
lin = d["linear"]
for c in lin["c"]:           # c[pole][output][input]: output 0 is CL
    c[0] = [x * s for x in c[0]]
lin["d"][0] = [x * s for x in lin["d"][0]]
for k in d["nonlinear"]["cl"]:
    d["nonlinear"]["cl"][k] *= s
json.dump(d, open(sys.argv[3], "w"), indent=1)
PY
for u in 17 26; do
  for m in "$rom" "$tmp/scaled.rom.json"; do
    $lco simulate "$case" --aero "rom:$m" --velocity $u --alpha0 0.2 --h0 0 --t-end 40 --no-plots \
      --out "$tmp/sim" >/dev/null 2>&1
    python3 - "$tmp/sim/summary.json" >>"$tmp/sim$u.txt" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(d["pitch_amplitude_rad"], d["plunge_amplitude_m"], d["frequency_hz"])
PY
  done
  python3 - "$tmp/sim$u.txt" "$u" "$eps" <<'PY'
import sys
a, b = [list(map(float, l.split())) for l in open(sys.argv[1])]
d = [100 * (y / x - 1) for x, y in zip(a, b)]
print("  %s m/s: shipped %.5f rad / %.6f m / %.4f Hz; lift x %.4f: %+.2f / %+.2f / %+.2f %%"
      % (sys.argv[2], a[0], a[1], a[2], 1 + float(sys.argv[3]), *d))
PY
done
