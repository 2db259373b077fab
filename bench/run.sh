#!/bin/bash
# make bench: vlib against its peers on the canonical scene (bench/SCENE.md
# in the shared benchmark kit), side by side in one run.
#
#   bench/run.sh BUILD_DIR
#
# Builds the peers with the kit's build_peers.sh (VolPack, VTK; Debian
# packages), then ROUNDS rounds, interleaved so machine drift hits all alike:
#   vlib  DVR and MIP at 256 and 512, VL_THREADS=2, and DVR 512 with 1 thread
#   the peers (the kit's run_peers.sh rounds: VolPack, VTK, VTK 1 thread)
# Medians pool the frames of all rounds.  Then images: vlib DVR against VTK
# (PSNR), vlib MIP against ref_mip.py (computed from the voxels).  Last line:
#   bench: key=value ...
# Env: KIT (default ../shared/bench), WORK (/tmp/vlib-peers), FRAMES (30),
# WARMUP (2), ROUNDS (2).
set -euo pipefail
BUILD="${1:-build}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
KIT="${KIT:-$ROOT/../shared/bench}"
export WORK="${WORK:-/tmp/vlib-peers}"
FRAMES="${FRAMES:-30}"
WARMUP="${WARMUP:-2}"
ROUNDS="${ROUNDS:-2}"
PY=/usr/bin/python3
OUT="$WORK/out"
LOGS="$WORK/logs-vlib"
[ -d "$KIT" ] || { echo "bench: no benchmark kit at $KIT (set KIT)"; exit 1; }

"$KIT/build_peers.sh"
mkdir -p "$OUT" "$LOGS"
rm -f "$LOGS"/*.log
VLB="$WORK/data/brainsmall.vlb"
DEN="$WORK/data/brainsmall.den"
BIN="$ROOT/$BUILD/bench_canonical"
[ -x "$BIN" ] || BIN="$BUILD/bench_canonical"

vlib_round() {
  local r=$1
  for s in 256 512; do
    for m in dvr mip; do
      VL_THREADS=2 "$BIN" "$VLB" "$s" "$m" "$FRAMES" "$WARMUP" "$OUT/vlib_${m}_$s.ppm" \
        > "$LOGS/vlib_${m}_${s}_$r.log"
    done
  done
  VL_THREADS=1 "$BIN" "$VLB" 512 dvr "$FRAMES" "$WARMUP" "$OUT/vlib_dvr_512_t1.ppm" \
    | sed 's/key=vlib_dvr_512 /key=vlib_dvr_512_t1 /; s/key=vlib_prep_dvr /key=vlib_prep_dvr_t1 /' \
    > "$LOGS/vlib_t1_$r.log"
}

for r in $(seq 1 "$ROUNDS"); do
  echo "### round $r: vlib (load average $(cut -d" " -f1 /proc/loadavg))"
  vlib_round "$r"
  echo "### round $r: peers"
  FRAMES="$FRAMES" ROUNDS=1 "$KIT/run_peers.sh" > "$LOGS/peers_$r.txt" 2>&1
  grep -h '^SAMPLES' "$WORK"/logs/*.log > "$LOGS/peers_$r.log" || true
done

echo "### images"
for s in 256 512; do
  $PY "$KIT/compare.py" "$OUT/vtk_composite_$s.png" "$OUT/vlib_dvr_$s.ppm" --shift | tee "$LOGS/cmp_dvr_$s.txt"
  [ -s "$OUT/ref_mip_$s.ppm" ] || $PY "$KIT/ref_mip.py" "$DEN" "$OUT/ref_mip_$s.ppm" --size "$s"
  $PY "$KIT/compare.py" "$OUT/ref_mip_$s.ppm" "$OUT/vlib_mip_$s.ppm" --shift | tee "$LOGS/cmp_mip_$s.txt"
done

$PY - "$LOGS" <<'PYEOF'
import glob, os, re, sys
logs = sys.argv[1]
samples = {}
for path in glob.glob(os.path.join(logs, "*.log")):
    for line in open(path):
        if line.startswith(("SAMPLES ", "PREP ")):
            key, ms = line.split()[1:3]
            samples.setdefault(key[4:], []).extend(float(x) for x in ms[3:].split(",") if x)
def median(v):
    v = sorted(v); n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
med = {k: median(v) for k, v in samples.items() if v}
for k in sorted(med):
    print("median %-24s %9.2f ms  (%d frames)" % (k, med[k], len(samples[k])))
out = {}
def ratio(name, a, b):
    if a in med and b in med and med[b] > 0:
        out[name] = med[a] / med[b]
for s in (256, 512):
    ratio("dvr%d_vs_volpack_raw" % s, "vlib_dvr_%d" % s, "volpack_raw_%d" % s)
    ratio("dvr%d_vs_vtk" % s, "vlib_dvr_%d" % s, "vtk_cast_%d" % s)
    ratio("mip%d_vs_vtk" % s, "vlib_mip_%d" % s, "vtk_mip_%d" % s)
if "vlib_dvr_512" in med and "vlib_dvr_512_t1" in med:
    out["threads2_speedup_dvr512"] = med["vlib_dvr_512_t1"] / med["vlib_dvr_512"]
for name in ("dvr_256", "dvr_512", "mip_256", "mip_512"):
    path = os.path.join(logs, "cmp_%s.txt" % name)
    if os.path.exists(path):
        m = re.search(r"psnr_db=([0-9.]+)", open(path).read())
        if m:
            out["psnr_%s" % name] = float(m.group(1))
for k in ("vlib_dvr_256", "vlib_dvr_512", "vlib_mip_256", "vlib_mip_512", "vlib_prep_dvr"):
    if k in med:
        out[k + "_ms"] = med[k]
print("bench: " + " ".join("%s=%.2f" % kv for kv in out.items()))
PYEOF
