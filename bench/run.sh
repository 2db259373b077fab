#!/bin/bash
# make bench: vlib against its peers on the canonical scene (bench/SCENE.md
# in the shared benchmark kit), side by side in one run, and vlib's general
# path on the chapter's Figure 8.3 against a plain C loop.
#
#   bench/run.sh BUILD_DIR
#
# Builds the peers with the kit's build_peers.sh (VolPack, VTK; Debian
# packages), then ROUNDS rounds, interleaved so machine drift hits all alike:
#   vlib   DVR 512 on 2 threads and on 1 taking turns frame by frame in one
#          process (their ratio is a target: side by side, frames see the
#          same machine), then on two processes; MIP 512, DVR and MIP 256
#   Fig83  bench_fig83 (vlib, VL_THREADS=1) between two runs of
#          bench_fig83_plain (one thread)
#   peers  the kit's run_peers.sh rounds: VolPack, VTK, VTK 1 thread
# Medians pool the frames of all rounds.  Then images: vlib DVR against VTK
# (PSNR), vlib MIP against ref_mip.py (computed from the voxels), vlib's
# Figure 8.3 against the plain loop's.  Peak memory is the largest resident
# size of the canonical runs, against the budget 2 x dataset bytes +
# 2 x image bytes (512^2 RGB) + 16 MiB.  Then each target, met or not, and
# the last line:
#   bench: key=value ...
# Env: KIT (default ../shared/bench), WORK (/tmp/vlib-peers), FRAMES (30),
# WARMUP (2), ROUNDS (2), FIG_FRAMES (3), FIG_WARMUP (1).
set -euo pipefail
BUILD="${1:-build}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
KIT="${KIT:-$ROOT/../shared/bench}"
export WORK="${WORK:-/tmp/vlib-peers}"
FRAMES="${FRAMES:-30}"
WARMUP="${WARMUP:-2}"
ROUNDS="${ROUNDS:-2}"
FIG_FRAMES="${FIG_FRAMES:-3}"
FIG_WARMUP="${FIG_WARMUP:-1}"
PY=/usr/bin/python3
OUT="$WORK/out"
LOGS="$WORK/logs-vlib"
[ -d "$KIT" ] || { echo "bench: no benchmark kit at $KIT (set KIT)"; exit 1; }

"$KIT/build_peers.sh"
mkdir -p "$OUT" "$LOGS"
rm -f "$LOGS"/*.log "$LOGS"/*.txt
VLB="$WORK/data/brainsmall.vlb"
DEN="$WORK/data/brainsmall.den"
bin() { if [ -x "$ROOT/$BUILD/$1" ]; then echo "$ROOT/$BUILD/$1"; else echo "$BUILD/$1"; fi; }
BIN="$(bin bench_canonical)"
FIG="$(bin bench_fig83)"
PLAIN="$(bin bench_fig83_plain)"

vlib_run() {   # vlib_run SIZE MODE ROUND: 2 threads
  VL_THREADS=2 "$BIN" "$VLB" "$1" "$2" "$FRAMES" "$WARMUP" "$OUT/vlib_$2_$1.ppm" \
    > "$LOGS/vlib_$2_$1_$3.log"
}

vlib_round() {
  local r=$1
  # DVR 512 on 2 threads and 1 by turns (keys vlib_dvr_512, vlib_dvr_512_t1),
  # then on two processes: their ratios are targets
  VL_BENCH_THREADS=2,1 "$BIN" "$VLB" 512 dvr "$FRAMES" "$WARMUP" "$OUT/vlib_dvr_512.ppm" \
    > "$LOGS/vlib_dvr_512_$r.log"
  # two processes (one slave over loopback) against one, one thread each
  VL_THREADS=1 VL_BENCH_SLAVES=1 "$BIN" "$VLB" 512 dvr "$FRAMES" "$WARMUP" "$OUT/vlib_dvr_512_mpi2.ppm" \
    > "$LOGS/vlib_mpi2_$r.log"
  vlib_run 512 mip "$r"
  vlib_run 256 dvr "$r"
  vlib_run 256 mip "$r"
}

fig_round() {   # the plain loop before and after vlib: the machine's drift hits both alike
  local r=$1
  "$PLAIN" "$FIG_FRAMES" "$FIG_WARMUP" "$OUT/plain_fig83.ppm" > "$LOGS/fig83_plain_${r}a.log"
  VL_THREADS=1 "$FIG" "$FIG_FRAMES" "$FIG_WARMUP" "$OUT/vlib_fig83.ppm" > "$LOGS/fig83_vlib_$r.log"
  "$PLAIN" "$FIG_FRAMES" "$FIG_WARMUP" "$OUT/plain_fig83.ppm" > "$LOGS/fig83_plain_${r}b.log"
}

for r in $(seq 1 "$ROUNDS"); do
  echo "### round $r: vlib (load average $(cut -d" " -f1 /proc/loadavg))"
  vlib_round "$r"
  echo "### round $r: Figure 8.3, vlib and the plain loop (load average $(cut -d" " -f1 /proc/loadavg))"
  fig_round "$r"
  echo "### round $r: peers (load average $(cut -d" " -f1 /proc/loadavg))"
  FRAMES="$FRAMES" ROUNDS=1 "$KIT/run_peers.sh" > "$LOGS/peers_$r.txt" 2>&1
  grep -h '^SAMPLES' "$WORK"/logs/*.log > "$LOGS/peers_$r.log" || true
done

echo "### images"
for s in 256 512; do
  $PY "$KIT/compare.py" "$OUT/vtk_composite_$s.png" "$OUT/vlib_dvr_$s.ppm" --shift | tee "$LOGS/cmp_dvr_$s.txt"
  [ -s "$OUT/ref_mip_$s.ppm" ] || $PY "$KIT/ref_mip.py" "$DEN" "$OUT/ref_mip_$s.ppm" --size "$s"
  $PY "$KIT/compare.py" "$OUT/ref_mip_$s.ppm" "$OUT/vlib_mip_$s.ppm" --shift | tee "$LOGS/cmp_mip_$s.txt"
done
$PY "$KIT/compare.py" "$OUT/plain_fig83.ppm" "$OUT/vlib_fig83.ppm" | tee "$LOGS/cmp_fig83.txt"

$PY - "$LOGS" "$VLB" <<'PYEOF'
import glob, os, re, sys
logs, vlb = sys.argv[1], sys.argv[2]
# the dataset's bytes, from the VLB header: dimensions, channels, type
head = [l.split() for l in open(vlb, "rb").read(4096).decode("latin-1").splitlines() if not l.startswith("#")]
size = {"uint8": 1, "int8": 1, "uint16": 2, "int16": 2, "uint32": 4, "int32": 4, "float": 4, "double": 8}
dims = [int(x) for x in head[1]]
data_bytes = dims[0] * dims[1] * dims[2] * int(head[2][0]) * size[head[3][0]]
samples, mem = {}, {}
for path in glob.glob(os.path.join(logs, "*.log")):
    for line in open(path):
        if line.startswith(("SAMPLES ", "PREP ", "CPU ")):
            tag, key, ms = line.split()[:3]
            key = key[4:] + ("_cpu" if tag == "CPU" else "")
            samples.setdefault(key, []).extend(float(x) for x in ms[3:].split(",") if x)
        elif line.startswith("MEM "):
            key, kib = line.split()[1:3]
            mem[key[4:]] = max(mem.get(key[4:], 0), int(kib.split("=")[1]))
def median(v):
    v = sorted(v); n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
med = {k: median(v) for k, v in samples.items() if v}
for k in sorted(med):
    print("median %-26s %10.2f ms  (%d frames)" % (k, med[k], len(samples[k])))
out = {}
def ratio(name, a, b):
    if a in med and b in med and med[b] > 0:
        out[name] = med[a] / med[b]
for s in (256, 512):
    ratio("dvr%d_vs_volpack_raw" % s, "vlib_dvr_%d" % s, "volpack_raw_%d" % s)
    ratio("dvr%d_vs_vtk" % s, "vlib_dvr_%d" % s, "vtk_cast_%d" % s)
    ratio("mip%d_vs_vtk" % s, "vlib_mip_%d" % s, "vtk_mip_%d" % s)
ratio("fig83_vs_plain", "vlib_fig83", "plain_fig83")
ratio("fig83_vs_plain_cpu", "vlib_fig83_cpu", "plain_fig83_cpu")
if "vlib_dvr_512" in med and "vlib_dvr_512_t1" in med:
    out["threads2_speedup_dvr512"] = med["vlib_dvr_512_t1"] / med["vlib_dvr_512"]
if "vlib_dvr_512_mpi2" in med and "vlib_dvr_512_t1" in med:
    out["procs2_speedup_dvr512"] = med["vlib_dvr_512_t1"] / med["vlib_dvr_512_mpi2"]
for name in ("dvr_256", "dvr_512", "mip_256", "mip_512", "fig83"):
    path = os.path.join(logs, "cmp_%s.txt" % name)
    if os.path.exists(path):
        m = re.search(r"psnr_db=([0-9.]+|inf)", open(path).read())
        if m:
            out["psnr_%s" % name] = float(m.group(1))
# one process rendering the canonical scene (the MPI run's resident size
# is mostly the MPI runtime's)
canon = [v for k, v in mem.items() if k.startswith(("vlib_dvr", "vlib_mip")) and not k.endswith("_mpi2")]
if canon and data_bytes:
    budget = (2 * data_bytes + 2 * 512 * 512 * 3 + 16 * 1024 * 1024) / 1024.0
    out["peak_rss_kib"] = max(canon)
    out["mem_budget_kib"] = budget
    out["mem_vs_budget"] = max(canon) / budget
for k in ("vlib_dvr_256", "vlib_dvr_512", "vlib_mip_256", "vlib_mip_512", "vlib_prep_dvr", "vlib_prep_mip",
          "vlib_fig83", "plain_fig83"):
    if k in med:
        out[k + "_ms"] = med[k]
targets = [("dvr256_vs_volpack_raw", "<=", 1.0), ("dvr512_vs_volpack_raw", "<=", 2.0),
           ("dvr256_vs_vtk", "<=", 0.25), ("dvr512_vs_vtk", "<=", 0.25), ("mip512_vs_vtk", "<=", 0.25),
           ("fig83_vs_plain", "<=", 1.5), ("threads2_speedup_dvr512", ">=", 1.85),
           ("psnr_dvr_256", ">=", 30.0), ("psnr_mip_512", ">=", 40.0), ("mem_vs_budget", "<=", 1.0)]
met = 0
for key, op, bound in targets:
    v = out.get(key)
    ok = v is not None and (v <= bound if op == "<=" else v >= bound)
    met += ok
    print("target %-24s %s %-5g %s" % (key, op, bound, "n/a" if v is None else
                                         "%.3f  %s" % (v, "met" if ok else "NOT met")))
out["targets_met"] = met
out["targets"] = len(targets)
print("bench: " + " ".join(("%s=%d" if isinstance(v, int) else "%s=%.2f") % (k, v) for k, v in out.items()))
PYEOF
